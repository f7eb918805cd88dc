// End-to-end accuracy of the pipeline on phantoms with a known cavity: sections (issue: cross-sections), surfaces
// (lofting), sequences and the acoustic client. Every figure is measured against the phantom's exact ground truth.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>

#include "test_paths.hpp"
#include <vtrecon/acoustics/analyse_tract.hpp>
#include <vtrecon/acoustics/area_function.hpp>
#include <vtrecon/acoustics/find_formants.hpp>
#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/cavity/compare_sections.hpp>
#include <vtrecon/cavity/compare_surfaces.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/scene_io.hpp>

using namespace vtrecon;

namespace {

PhantomOptions default_phantom_options(bool branches = true) {
  PhantomOptions o;
  if (branches) o.branches = {"piriform", "vallecula", "sublingual", "interdental"};
  o.gap_mm = 0.5;
  o.overlap_mm = 1.0;
  return o;
}

FrameResult run(const Scene& scene, BoundaryMethod method, LoftMethod loft, double spacing = 2.0) {
  ReconstructOptions o;
  o.method = method;
  o.loft = loft;
  o.spacing_mm = spacing;
  EmbreeScene bvh = build_scene_bvh(scene);
  return reconstruct_frame(scene, bvh, o);
}

// The main tube: s ranges of the branches (with a 2 mm margin) are left out.
CompareSectionsOptions main_tube_only(const PhantomResult& ph) {
  CompareSectionsOptions c;
  for (const PhantomBranch& b : ph.branches) c.exclude_s_mm.push_back({b.s_begin_mm - 2.0, b.s_end_mm + 2.0});
  return c;
}

void expect_section_accuracy(const PhantomResult& ph, const FrameResult& r, const char* what) {
  // No plane of the main tube leaks (LoS, which sees only star-shaped regions, may leak where a side branch opens).
  const CompareSectionsOptions tube = main_tube_only(ph);
  int leaked_in_tube = 0, leaked = 0;
  for (int i : r.leaked_planes) {
    ++leaked;
    const double s = r.sections[i].s;
    bool in_branch = false;
    for (const auto& [a, b] : tube.exclude_s_mm) in_branch = in_branch || (s >= a && s <= b);
    if (!in_branch) ++leaked_in_tube;
    if (!in_branch) std::printf("[figures] %s: plane %d (s = %.2f mm) leaked: %s\n", what, i, s,
                                r.sections[i].diagnostics.message.c_str());
  }
  // GC: none. LoS sees only star-shaped regions: one plane 2 mm in front of the lip seam (s = 160.5 mm), where the
  // sublingual and interdental spaces close, still leaks; counted here so that any further leak fails.
  EXPECT_LE(leaked_in_tube, std::string(what).rfind("LoS", 0) == 0 ? 1 : 0) << what;
  std::printf("[figures] %s: %d planes leaked (%d in the main tube)\n", what, leaked, leaked_in_tube);
  const SectionsComparison c = compare_sections(r.sections, ph.cavity, tube);
  EXPECT_GT(c.compared, 40) << what;
  EXPECT_LE(c.median_abs_error, 0.005) << what;
  EXPECT_LE(c.p95_abs_error, 0.02) << what;
  std::printf("[figures] %s: %d sections, |area error| median %.3f%% p95 %.3f%% max %.3f%%\n", what, c.compared,
              100 * c.median_abs_error, 100 * c.p95_abs_error, 100 * c.max_abs_error);
}

}  // namespace

TEST(ReconstructPhantom, GcAndLosSectionsMatchTheTruthOnTheDefaultPhantom) {
  const PhantomResult ph = make_phantom(default_phantom_options());
  expect_section_accuracy(ph, run(ph.scene, BoundaryMethod::gc, LoftMethod::none), "GC");
  expect_section_accuracy(ph, run(ph.scene, BoundaryMethod::los, LoftMethod::none), "LoS");
}

TEST(ReconstructPhantom, GcFindsTheSideCavitiesWhereTheTruthHasThem) {
  const PhantomResult ph = make_phantom(default_phantom_options());
  const FrameResult r = run(ph.scene, BoundaryMethod::gc, LoftMethod::none);
  const SectionsComparison c = compare_sections(r.sections, ph.cavity);
  std::printf("[figures] GC polygon counts equal to the truth in %.1f%% of %d sections\n",
              100 * c.polygon_count_agreement, c.compared);
  EXPECT_GE(c.polygon_count_agreement, 0.95);
  // Both piriform fossae: sections low in the pharynx with three separate polygons, as in the truth.
  int three = 0;
  for (const SectionTruth& t : c.sections) three += (t.truth_polygons == 3 && t.polygons == 3) ? 1 : 0;
  EXPECT_GE(three, 3);
}

TEST(ReconstructPhantom, SameAccuracyRotatedTranslatedAndInMetres) {
  PhantomOptions o = default_phantom_options();
  Eigen::Affine3d t = Eigen::Translation3d(120.0, -40.0, 35.0) *
                      Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 2, 0.5).normalized());
  o.placement = t.matrix();
  const PhantomResult ph = make_phantom(o);
  // Through files in metres: the scene loader converts to millimetres.
  const auto dir = test::scratch_dir("phantom_metres");
  write_phantom(ph, o, dir, Units::m);
  const Scene scene = load_scene(dir / "scene.json");
  ASSERT_EQ(scene.articulators.size(), ph.scene.articulators.size());
  expect_section_accuracy(ph, run(scene, BoundaryMethod::gc, LoftMethod::none), "GC placed, metres");
  expect_section_accuracy(ph, run(scene, BoundaryMethod::los, LoftMethod::none), "LoS placed, metres");
}

TEST(ReconstructPhantom, TubeLoftOfTheMainTractMatchesTheTruth) {
  const PhantomResult ph = make_phantom(default_phantom_options(false));
  const FrameResult r = run(ph.scene, BoundaryMethod::gc, LoftMethod::tube, 1.0);
  ASSERT_TRUE(r.certification.has_value()) << r.loft_error;
  EXPECT_TRUE(r.certification->certified());
  const SurfaceComparison c = compare_surfaces(r.surface, ph.cavity);
  std::printf("[figures] tube loft (GC, 1 mm planes): mean %.4f mm p95 %.4f mm max %.4f mm volume %.3f%%\n", c.mean,
              c.p95, c.max, 100 * c.volume_error);
  EXPECT_LE(c.mean, 0.08);
  EXPECT_LE(c.p95, 0.3);
  EXPECT_LE(std::abs(c.volume_error), 0.005);
}

// Issue 5: the branching loft of GC sections with adaptive planes at topology events and contour steps
// (refine_sections.hpp) against the full ground truth, side branches included, at 2 mm and 1 mm planes.
TEST(ReconstructPhantom, BranchingLoftKeepsTheSideBranches) {
  const PhantomResult ph = make_phantom(default_phantom_options());
  for (const double spacing : {2.0, 1.0}) {
    const FrameResult r = run(ph.scene, BoundaryMethod::gc, LoftMethod::branching, spacing);
    ASSERT_TRUE(r.certification.has_value()) << r.loft_error;
    const MeshCheck& k = r.certification->check;
    EXPECT_TRUE(r.certification->certified()) << spacing << " mm: " << to_json(*r.certification).dump();
    EXPECT_TRUE(k.closed && k.manifold && k.outward) << spacing;
    EXPECT_EQ(k.self_intersections, 0) << spacing;
    EXPECT_EQ(k.components, 1) << spacing;
    const SurfaceComparison c = compare_surfaces(r.surface, ph.cavity);
    const nlohmann::json& refine = r.loft_diagnostics.at("refine");
    std::printf("[figures] branching loft (GC, %.0f mm planes, %d inserted): mean %.4f mm p95 %.4f mm max %.4f mm "
                "volume %.3f%%; loft %.3f s, certification %.3f s\n",
                spacing, refine.at("inserted_planes").get<int>(), c.mean, c.p95, c.max, 100 * c.volume_error,
                r.times.loft, r.times.certify);
    EXPECT_LE(c.mean, 0.08) << spacing;
    EXPECT_LE(c.p95, 0.3) << spacing;
    EXPECT_LE(c.max, 1.0) << spacing;
    EXPECT_LE(std::abs(c.volume_error), 0.005) << spacing;
    // Every side branch is there: each point of the ground truth, pockets included (4 to 6.5 mm deep), lies within
    // 1 mm of the loft, and each pocket begins blind exactly once.
    EXPECT_LE(c.b_to_a.max, 1.0) << spacing;
    EXPECT_EQ(r.loft_diagnostics.at("branch_starts").get<int>(), static_cast<int>(ph.branches.size())) << spacing;
    // Each pocket's blind end, its opening and the flat top of a merged pocket are events that got planes.
    EXPECT_GE(refine.at("topology_events").get<int>() + refine.at("step_events").get<int>(), 9) << spacing;
    // The refinement did its work: it inserted planes at the events, kept most of them, and listed what it found.
    const int inserted = refine.at("inserted_planes").get<int>(), failed = refine.at("failed_planes").get<int>();
    EXPECT_GT(inserted, 0) << spacing;
    EXPECT_LT(failed, inserted) << spacing;
    EXPECT_FALSE(refine.at("events").empty()) << spacing;
  }
  // 0.1 mm surface noise, 0.5 mm planes: refined slabs of 0.25 mm next to the cusp where a piriform fossa merges
  // into the tract can fold their band (one plane at s = 17.3 mm when this was written); such planes are dropped
  // again and the surface is still certified and as accurate.
  PhantomOptions noisy = default_phantom_options();
  noisy.noise_mm = 0.1;
  const PhantomResult pn = make_phantom(noisy);
  const FrameResult r = run(pn.scene, BoundaryMethod::gc, LoftMethod::branching, 0.5);
  ASSERT_TRUE(r.certification.has_value()) << r.loft_error;
  EXPECT_TRUE(r.certification->certified()) << to_json(*r.certification).dump();
  const SurfaceComparison c = compare_surfaces(r.surface, pn.cavity);
  std::printf("[figures] branching loft (GC, 0.5 mm planes, noise 0.1 mm, %d planes inserted, %d dropped): mean %.4f mm "
              "p95 %.4f mm max %.4f mm volume %.3f%%\n",
              r.loft_diagnostics.at("refine").at("inserted_planes").get<int>(),
              r.loft_diagnostics.at("refine").at("dropped_planes").get<int>(), c.mean, c.p95, c.max,
              100 * c.volume_error);
  EXPECT_LE(c.mean, 0.08);
  EXPECT_LE(c.p95, 0.3);
  EXPECT_LE(c.max, 1.0);
  EXPECT_LE(std::abs(c.volume_error), 0.005);
}

TEST(ReconstructPhantom, SequenceKeepsTheTubeConnectivityAndEveryFrameIsCertified) {
  PhantomOptions o = default_phantom_options(false);
  const AreaFunctionMm from = area_function_preset("a"), to = area_function_preset("i");
  std::optional<MatrixX3i> faces;
  int frames = 0;
  make_phantom_sequence(o, from, to, 30, [&](int, const PhantomResult& ph) {
    ReconstructOptions ro;
    ro.method = BoundaryMethod::los;
    ro.loft = LoftMethod::tube;
    ro.tube.samples = 64;
    ro.planes = 80;  // a fixed count: the tract's length changes from /a/ to /i/
    EmbreeScene bvh = build_scene_bvh(ph.scene);
    const FrameResult r = reconstruct_frame(ph.scene, bvh, ro);
    ASSERT_TRUE(r.certification.has_value()) << r.loft_error;
    EXPECT_TRUE(r.certification->certified()) << "frame " << frames;
    EXPECT_TRUE(r.leaked_planes.empty()) << "frame " << frames << ": " << r.leaked_planes.size() << " leaked, first " << (r.leaked_planes.empty() ? std::string() : r.sections[r.leaked_planes[0]].diagnostics.message);
    if (!faces) faces = r.surface.F;
    else EXPECT_TRUE(*faces == r.surface.F) << "frame " << frames << " changed connectivity";
    ++frames;
  });
  EXPECT_EQ(frames, 30);
}

TEST(ReconstructPhantom, FormantsOfTheReconstructionMatchTheGroundTruth) {
  const PhantomResult ph = make_phantom(default_phantom_options(false));
  const FrameResult r = run(ph.scene, BoundaryMethod::gc, LoftMethod::none, 1.0);
  std::vector<double> s, a;
  for (const Section& sec : r.sections) {
    if (sec.polygons.empty()) continue;
    s.push_back(sec.s);
    a.push_back(sec.area);
  }
  // Same loss rule on both sides (no perimeters: circular sections assumed) so only the areas differ.
  const acoustics::AreaFunction rec = acoustics::sections_to_area_function(s, a, {}, "reconstruction");
  acoustics::AreaFunction truth;
  const int n = 350;
  for (int k = 0; k < n; ++k) {
    const double len = ph.area_function.length_mm / n;
    truth.length.push_back(len * 1e-3);
    truth.area.push_back(ph.area_function.area_at((k + 0.5) * len) * 1e-6);
  }
  const acoustics::TubeModelOptions model;
  const auto fr = acoustics::find_formants(rec, model).formants;
  const auto ft = acoustics::find_formants(truth, model).formants;
  ASSERT_GE(fr.size(), 4u);
  ASSERT_GE(ft.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    std::printf("[figures] F%d reconstruction %.1f Hz, ground truth %.1f Hz (%.2f%%)\n", k + 1, fr[k].frequency,
                ft[k].frequency, 100 * (fr[k].frequency / ft[k].frequency - 1));
    EXPECT_NEAR(fr[k].frequency / ft[k].frequency, 1.0, 0.01) << "F" << k + 1;
  }
}
