// Issue 15's defect phantoms through the whole pipeline, run as a new user would: only the glottis and lips
// landmarks (grid auto_midline), default options, against the exact ground truth of each phantom (the designed
// cavity: a defect changes the articulators, never the truth). The targets are: every plane reconstructs, a
// certified surface, mean <= 0.05 mm and max <= 1 mm where walls exist, volume within 3 % (missing patch) or 0.5 %.
// Where a target is not met yet the bound is the figure measured on 2026-12-17 plus a margin, and the comment says
// so (docs/phantom.md "Defects of real models" gives the table).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "section_dump.hpp"
#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/cavity/compare_surfaces.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/geom/slice_mesh.hpp>

using namespace vtrecon;

namespace {

struct Figures {
  int planes = 0, reconstructed = 0, stretches = 0;
  bool certified = false;
  double mean = 0, max = 0, volume_error = 0;  // mm, mm, relative (surface volume against the truth's)
};

// The phantom with one defect (the tool's defaults: `vtrecon phantom --defect NAME`), reconstructed from the
// glottis and lips landmarks alone.
Figures run_defect(PhantomDefects d, const std::string& vowel = "a", ReconstructOptions o = {}) {
  PhantomOptions po;
  po.area_function = area_function_preset(vowel);
  po.defects = d;
  PhantomResult ph = make_phantom(po);
  ph.scene.landmarks.midline.clear();
  o.grid = GridKind::auto_midline;
  const EmbreeScene bvh = build_scene_bvh(ph.scene);
  const FrameResult r = reconstruct_frame(ph.scene, bvh, o);
  Figures f;
  f.planes = static_cast<int>(r.sections.size());
  for (const Section& s : r.sections) f.reconstructed += s.polygons.empty() ? 0 : 1;
  f.stretches = static_cast<int>(r.stretches.size());
  f.certified = r.certification && r.certification->certified();
  if (f.certified) {
    const SurfaceComparison c = compare_surfaces(r.surface, ph.cavity);
    f.mean = c.mean;
    f.max = c.max;
    f.volume_error = c.a.volume_mm3 / c.b.volume_mm3 - 1.0;
  }
  std::printf("[defects] %d/%d planes, %d stretch(es), certified %d, mean %.4f mm, max %.3f mm, volume %+.3f %%\n",
              f.reconstructed, f.planes, f.stretches, f.certified ? 1 : 0, f.mean, f.max, 100 * f.volume_error);
  return f;
}

void expect_clean(const Figures& f) {
  EXPECT_EQ(f.reconstructed, f.planes);
  EXPECT_EQ(f.stretches, 1);
  ASSERT_TRUE(f.certified);
  EXPECT_LE(f.mean, 0.05);
  EXPECT_LE(f.max, 1.0);
  EXPECT_LE(std::abs(f.volume_error), 0.005);
}

}  // namespace

// The larynx seam is a plane at 20 degrees to the slicing planes: the region must not slide into it.
TEST(DefectPhantom, GrazingSeamGivesNoFalseAir) {
  PhantomDefects d;
  d.seam = true;
  expect_clean(run_defect(d));
}

// The pharynx given as its cavity-facing sheet only (like the Badin pharynx): GC must not go round its ends.
TEST(DefectPhantom, OpenSheetPharynx) {
  PhantomDefects d;
  d.open_sheet = "pharynx";
  expect_clean(run_defect(d));
}

// A 4 mm hole in the velum's cavity wall with six non-manifold fins inside the tissue.
TEST(DefectPhantom, HoleAndNonManifoldVelum) {
  PhantomDefects d;
  d.nonmanifold = "velum";
  expect_clean(run_defect(d));
}

// Gaps of 2, 4 and 8 mm (tongue-pharynx, palate-mandible, pharynx-velum).
TEST(DefectPhantom, GapsOfTwoFourAndEightMillimetres) {
  PhantomDefects d;
  d.gap = true;
  const Figures f = run_defect(d);
  // Measured: every plane (the 5 inside the 8 mm pharynx-velum gap see no velum wall at all and are closed by the
  // previous section's outline, outline_fill), one certified surface, mean 0.055 mm, max 3.4 mm, volume +0.007 %
  // (before the neck rules of detect_boundary_sealed: 0.20 mm, 8.0 mm, +2.1 %, the 2 mm slit taken as air up to
  // its far end). Volume target met; mean and max not yet (0.05, 1 mm): the slit's mouth is rounded, and the
  // neck's chord sits one disk inside it.
  EXPECT_EQ(f.reconstructed, f.planes);
  EXPECT_EQ(f.stretches, 1);
  ASSERT_TRUE(f.certified);
  EXPECT_LE(f.mean, 0.07);
  EXPECT_LE(f.max, 4.5);
  EXPECT_LE(std::abs(f.volume_error), 0.005);
}

// A 1.5 mm slit joins a closed pocket to the mouth: the pocket is outside air.
TEST(DefectPhantom, VestibuleThroughASlit) {
  PhantomDefects d;
  d.vestibule = true;
  const Figures f = run_defect(d);
  EXPECT_EQ(f.reconstructed, f.planes);
  ASSERT_TRUE(f.certified);
  // Measured at default options: mean 0.13 mm, max 6.4 mm, volume +1.4 %: the pocket is taken (it is enclosed, so no
  // leak calls for a seal; target 0.5 %, no pocket).
  EXPECT_LE(f.mean, 0.16);
  EXPECT_LE(std::abs(f.volume_error), 0.018);
}

// The same with GC's pocket rule on (GcOptions::pocket_neck_ratio, off by default because a side branch joined through
// a narrow channel looks the same in a plane): the pocket behind the slit is left out.
TEST(DefectPhantom, VestibuleLeftOutByThePocketRule) {
  PhantomDefects d;
  d.vestibule = true;
  ReconstructOptions o;
  o.gc.pocket_neck_ratio = 0.5;
  const Figures f = run_defect(d, "a", o);
  EXPECT_EQ(f.reconstructed, f.planes);
  ASSERT_TRUE(f.certified);
  // Measured: mean 0.026 mm, max 1.7 mm (the slit's mouth), volume -0.16 %: the mean and volume targets are met.
  EXPECT_LE(f.mean, 0.05);
  EXPECT_LE(f.max, 2.5);
  EXPECT_LE(std::abs(f.volume_error), 0.005);
}

// A window 30 mm long and 15 mm wide through the pharynx wall (vowel /i/: its pharynx is wide enough for it).
TEST(DefectPhantom, MissingWallPatch) {
  PhantomDefects d;
  d.wall_patch = true;
  const Figures f = run_defect(d, "i");
  EXPECT_EQ(f.reconstructed, f.planes);
  EXPECT_EQ(f.stretches, 1);
  ASSERT_TRUE(f.certified);
  // Measured: volume -5.5 % (target 3 %): the seals across the window are straight chords, the wall was round.
  EXPECT_LE(std::abs(f.volume_error), 0.065);
}

// The same window with curved seals (seal.curve, off by default): the seals continue the tube's wall across it.
TEST(DefectPhantom, MissingWallPatchWithCurvedSeals) {
  PhantomDefects d;
  d.wall_patch = true;
  ReconstructOptions o;
  o.seal.curve.enabled = true;
  const Figures f = run_defect(d, "i", o);
  EXPECT_EQ(f.reconstructed, f.planes);
  EXPECT_EQ(f.stretches, 1);
  ASSERT_TRUE(f.certified);
  // Measured: volume -2.5 %, mean 0.12 mm, max 3.4 mm (straight seals: -5.5 %, 0.24, 8.5).
  EXPECT_LE(std::abs(f.volume_error), 0.03);
  EXPECT_LE(f.mean, 0.15);
  EXPECT_LE(f.max, 4.5);
}

// Stable under motion (issue 15) where every wall exists: the default phantom's tongue moved 0.1 mm towards the
// palate moves the surface by about that much there and nowhere else (grid held fixed: the phantom's midline).
TEST(DefectPhantom, TenthOfAMillimetreOfTongueMotionMovesTheSurfaceByAboutThat) {
  PhantomOptions po;
  po.area_function = area_function_preset("a");
  const PhantomResult ph = make_phantom(po);
  Scene moved = ph.scene;
  for (Articulator& a : moved.articulators)
    if (a.role == Role::tongue) a.mesh.V.col(2).array() += 0.1;
  const ReconstructOptions o;
  const FrameResult r0 = reconstruct_frame(ph.scene, build_scene_bvh(ph.scene), o);
  const FrameResult r1 = reconstruct_frame(moved, build_scene_bvh(moved), o);
  ASSERT_TRUE(r0.certification && r0.certification->certified());
  ASSERT_TRUE(r1.certification && r1.certification->certified());
  const SurfaceComparison c = compare_surfaces(r1.surface, r0.surface);
  std::printf("[defects] tongue moved 0.1 mm: surface moved mean %.4f p95 %.4f max %.4f mm\n", c.mean, c.p95, c.max);
  // Measured: mean 0.018, p95 0.10, max 0.29 mm (the contour resampling at the moved wall).
  EXPECT_LE(c.mean, 0.04);
  EXPECT_LE(c.p95, 0.15);
  EXPECT_LE(c.max, 0.4);
}

// Development aid (skipped unless VTRECON_DUMP_SECTIONS names a folder): a defect phantom's cuts, regions and seals
// per plane as JSON, with the truth's cut as "lumen_chains" (scripts/plot_section_dumps.py draws them).
// VTRECON_DUMP_DEFECT picks the defect: gap (default), vestibule, wall_patch (vowel /i/), seam, open_sheet.
TEST(DefectPhantom, DumpSections) {
  const char* dir = std::getenv("VTRECON_DUMP_SECTIONS");
  if (!dir) GTEST_SKIP() << "set VTRECON_DUMP_SECTIONS=DIR to write the sections";
  const std::string defect = std::getenv("VTRECON_DUMP_DEFECT") ? std::getenv("VTRECON_DUMP_DEFECT") : "gap";
  PhantomOptions po;
  po.area_function = area_function_preset(defect == "wall_patch" ? "i" : "a");
  po.defects.gap = defect == "gap";
  po.defects.vestibule = defect == "vestibule";
  po.defects.wall_patch = defect == "wall_patch";
  po.defects.seam = defect == "seam";
  if (defect == "open_sheet") po.defects.open_sheet = "pharynx";
  PhantomResult ph = make_phantom(po);
  ph.scene.landmarks.midline.clear();
  ReconstructOptions o;
  o.grid = GridKind::auto_midline;
  const EmbreeScene bvh = build_scene_bvh(ph.scene);
  const FrameResult r = reconstruct_frame(ph.scene, bvh, o);
  const MeshView tv{ph.cavity.V.data(), ph.cavity.num_vertices(), ph.cavity.F.data(), ph.cavity.num_faces()};
  for (size_t i = 0; i < r.sections.size(); ++i) {
    nlohmann::json j = test::section_dump_json(r.sections[i], r.slices[i]);
    const PlaneSlice cut = slice_mesh(tv, r.sections[i].plane, 99).slice;
    j["lumen"] = 0.0;
    for (const SlicePolyline& c : cut.chains) j["lumen_chains"].push_back(test::points_json(c.points));
    std::ofstream(std::string(dir) + "/plane_" + std::to_string(i) + ".json") << j.dump();
  }
}
