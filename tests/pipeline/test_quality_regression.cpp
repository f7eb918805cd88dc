// Mesh-quality regression: metrics of fixed configurations against the committed baseline
// tests/pipeline/quality_baseline.json. A change that makes any metric worse than its baseline by more than the
// stated tolerance fails; a better figure passes. Updating the baseline is a deliberate, reviewed change: run this
// test with VTRECON_PRINT_BASELINE=1 to print the measured values in the baseline's format.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <nlohmann/json.hpp>

#include "test_paths.hpp"
#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/cavity/compare_surfaces.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/cavity/remesh_surface.hpp>
#include <vtrecon/mesh/tet_quality.hpp>
#include <vtrecon/mesh/tetrahedralize.hpp>

using namespace vtrecon;

namespace {

nlohmann::json baseline() {
  std::ifstream in(test::source_dir() / "tests/pipeline/quality_baseline.json");
  return nlohmann::json::parse(in);
}

bool print_mode() { return std::getenv("VTRECON_PRINT_BASELINE") != nullptr; }

// "lower is better" metrics may grow by at most tol; "higher is better" may shrink by at most tol.
void expect_not_worse(const nlohmann::json& base, const nlohmann::json& got, const std::string& config) {
  for (const auto& [name, spec] : base.items()) {
    if (name.front() == '_') continue;
    const double b = spec.at("value").get<double>(), tol = spec.at("tolerance").get<double>();
    const double v = got.at(name).get<double>();
    if (spec.at("better").get<std::string>() == "lower")
      EXPECT_LE(v, b + tol) << config << "/" << name << " got worse than the baseline " << b;
    else
      EXPECT_GE(v, b - tol) << config << "/" << name << " got worse than the baseline " << b;
  }
}

PhantomOptions phantom(bool branches) {
  PhantomOptions o;
  if (branches) o.branches = {"piriform", "vallecula", "sublingual", "interdental"};
  o.gap_mm = 0.5;
  o.overlap_mm = 1.0;
  return o;
}

// GC boundaries (the default) on planes `spacing` mm apart, lofted with `loft`.
FrameResult reconstruct(const PhantomResult& ph, LoftMethod loft, double spacing) {
  ReconstructOptions o;
  o.loft = loft;
  o.spacing_mm = spacing;
  EmbreeScene bvh = build_scene_bvh(ph.scene);
  return reconstruct_frame(ph.scene, bvh, o);
}

nlohmann::json surface_metrics(const PhantomResult& ph, LoftMethod loft, double spacing) {
  const FrameResult r = reconstruct(ph, loft, spacing);
  EXPECT_TRUE(r.certification && r.certification->certified()) << r.loft_error;
  if (!r.certification) return {};
  const MeshCheck& c = r.certification->check;
  const SurfaceComparison cmp = compare_surfaces(r.surface, ph.cavity);
  return {{"certified", r.certification->certified() ? 1.0 : 0.0},
          {"self_intersections", double(c.self_intersections)},
          {"min_angle_deg", c.min_angle_deg.min},
          {"median_min_angle_deg", c.min_angle_deg.median},
          {"mean_distance_mm", cmp.mean},
          {"p95_distance_mm", cmp.p95},
          {"abs_volume_error", std::abs(cmp.volume_error)}};
}

// Element count (both directions: a band), inversions, shape, and volume against a reference volume.
nlohmann::json volume_metrics(const TetQuality& q, double reference_volume_mm3) {
  return {{"tets", double(q.tets)},
          {"tets_low", double(q.tets)},
          {"inverted", double(q.inverted)},
          {"min_dihedral_deg", q.min_dihedral_min_deg},
          {"max_radius_edge", q.radius_edge_max},
          {"abs_volume_error", std::abs(q.volume_mm3 / reference_volume_mm3 - 1.0)}};
}

void check(const std::string& config, const nlohmann::json& got) {
  if (print_mode()) std::printf("[baseline] \"%s\": %s\n", config.c_str(), got.dump().c_str());
  const nlohmann::json base = baseline();
  expect_not_worse(base.at(config), got, config);
}

}  // namespace

TEST(QualityRegression, TubeLoftOfTheDefaultPhantomWithoutBranches) {
  check("tube_gc_1mm", surface_metrics(make_phantom(phantom(false)), LoftMethod::tube, 1.0));
}

TEST(QualityRegression, BranchingLoftOfTheDefaultPhantom) {
  check("branching_gc_2mm", surface_metrics(make_phantom(phantom(true)), LoftMethod::branching, 2.0));
}

TEST(QualityRegression, VolumeMeshOfTheDefaultPhantomCavity) {
  const PhantomResult ph = make_phantom(phantom(true));
  const VolumeMeshResult vm = tetrahedralize(ph.cavity);
  const TetQuality q = tet_quality(vm.mesh);
  const double truth = ph.cavity_volume_mesh_mm3;
  check("volume_ground_truth_cavity", volume_metrics(q, truth));
}

// The reconstructed surface, not the smooth truth: bridge strips, knife-edge fins where a side branch merges, caps
// of blind ends. Mesh_3 stalled on it with the polyhedral domain; the bounds (no inversions, min dihedral
// >= 10 deg, max radius-edge <= 3, volume within 1 % of the surface) are asserted directly too.
TEST(QualityRegression, VolumeMeshOfTheReconstructedDefaultPhantom) {
  const PhantomResult ph = make_phantom(phantom(true));
  const FrameResult r = reconstruct(ph, LoftMethod::branching, 2.0);
  ASSERT_TRUE(r.certification && r.certification->certified()) << r.loft_error;
  const VolumeMeshResult vm = tetrahedralize(r.surface);
  const TetQuality q = tet_quality(vm.mesh);
  const double surface_volume = r.certification->check.volume;
  std::printf("[figures] reconstructed phantom volume mesh: %d tets, min dihedral %.2f deg, max radius-edge %.3f, "
              "volume %.1f mm^3 vs surface %.1f mm^3, %.1f s refine + %.1f s optimise\n",
              q.tets, q.min_dihedral_min_deg, q.radius_edge_max, q.volume_mm3, surface_volume,
              vm.diagnostics.seconds_refine, vm.diagnostics.seconds_optimise);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_GE(q.min_dihedral_min_deg, 10.0);
  EXPECT_LE(q.radius_edge_max, 3.0);
  EXPECT_LE(std::abs(q.volume_mm3 / surface_volume - 1.0), 0.01);
  // Every label of the surface reaches the boundary of the volume mesh (inlet, outlet, bridges, caps, walls).
  std::set<int> in(r.surface.labels.data(), r.surface.labels.data() + r.surface.labels.size());
  std::set<int> out(vm.mesh.boundary_labels.data(), vm.mesh.boundary_labels.data() + vm.mesh.boundary_labels.size());
  EXPECT_EQ(in, out);
  check("volume_reconstructed_branching_2mm", volume_metrics(q, surface_volume));
}

// Isotropic remeshing of the reconstructed surface: relaxation used to push vertices through the nearly touching
// sheets of the branching loft's fins (11 self-intersecting pairs at 1 mm); the retry keeps the input there.
TEST(QualityRegression, RemeshedReconstructionIsCertifiedAndAsAccurate) {
  const PhantomResult ph = make_phantom(phantom(true));
  const FrameResult r = reconstruct(ph, LoftMethod::branching, 2.0);
  ASSERT_TRUE(r.certification && r.certification->certified()) << r.loft_error;
  const RemeshResult m = remesh_surface(r.surface, {.target_edge_mm = 1.0});  // certified or throws
  EXPECT_TRUE(m.check.certified());
  EXPECT_EQ(m.check.self_intersections, 0);
  // Most of the surface is remeshed: only the neighbourhoods of the crossings keep their lofted triangles.
  EXPECT_LT(m.diagnostics.kept_faces, r.surface.num_faces() / 20);
  std::set<int> before(r.surface.labels.data(), r.surface.labels.data() + r.surface.labels.size());
  std::set<int> after(m.mesh.labels.data(), m.mesh.labels.data() + m.mesh.labels.size());
  EXPECT_EQ(before, after);
  const SurfaceComparison c = compare_surfaces(m.mesh, ph.cavity);
  std::printf("[figures] remeshed at 1 mm: %d faces (%d kept as lofted, %d retries), mean %.4f p95 %.4f max %.4f mm, "
              "volume %.3f%%\n", m.mesh.num_faces(), m.diagnostics.kept_faces, m.diagnostics.retries, c.mean, c.p95,
              c.max, 100 * c.volume_error);
  EXPECT_LE(c.mean, 0.05);
  EXPECT_LE(c.p95, 0.15);
  EXPECT_LE(std::abs(c.volume_error), 0.006);
}
