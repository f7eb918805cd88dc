// Mesh-quality regression: metrics of fixed configurations against the committed baseline
// tests/pipeline/quality_baseline.json. A change that makes any metric worse than its baseline by more than the
// stated tolerance fails; a better figure passes. Updating the baseline is a deliberate, reviewed change: run this
// test with VTRECON_PRINT_BASELINE=1 to print the measured values in the baseline's format.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_paths.hpp"
#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/cavity/compare_surfaces.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/mesh/mesh_volume.hpp>
#include <vtrecon/mesh/tet_quality.hpp>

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

nlohmann::json surface_metrics(const PhantomResult& ph, LoftMethod loft, double spacing) {
  ReconstructOptions o;
  o.loft = loft;
  o.spacing = spacing;
  EmbreeScene bvh = build_scene_bvh(ph.scene);
  const FrameResult r = reconstruct_frame(ph.scene, bvh, o);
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
  const VolumeMeshResult vm = mesh_volume(ph.cavity);
  const TetQuality q = tet_quality(vm.mesh);
  const double truth = ph.cavity_volume_mesh_mm3;
  check("volume_ground_truth_cavity",
        {{"tets", double(q.tets)},
         {"tets_low", double(q.tets)},
         {"inverted", double(q.inverted)},
         {"min_dihedral_deg", q.min_dihedral_min_deg},
         {"max_radius_edge", q.radius_edge_max},
         {"abs_volume_error", std::abs(q.volume_mm3 / truth - 1.0)}});
}
