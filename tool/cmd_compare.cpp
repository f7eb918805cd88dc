// vtrecon compare: surface distances (both directions), volumes, and area-function error between a
// reconstruction and a reference. Every accuracy figure of the project is measured with it.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include <vtrecon/cavity/compare_surfaces.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>

namespace vtrecon::tool {

namespace {

struct CompareArgs {
  std::string recon, truth, sections_a, sections_b;
  bool json = false;
  double samples_per_mm2 = 20.0;
  int min_samples = 20000;
  unsigned seed = 1;
};

int run_compare(const CompareArgs& args) {
  const TriMesh a = load_mesh(args.recon);
  const TriMesh b = load_mesh(args.truth);
  CompareOptions o;
  o.samples_per_mm2 = args.samples_per_mm2;
  o.min_samples = args.min_samples;
  o.max_samples = std::max(o.max_samples, o.min_samples);
  o.seed = args.seed;
  spdlog::info("comparing {} ({} faces) with {} ({} faces)", args.recon, a.num_faces(), args.truth, b.num_faces());
  SurfaceComparison c = compare_surfaces(a, b, o);
  if (!args.sections_a.empty() || !args.sections_b.empty()) {
    if (args.sections_a.empty() || args.sections_b.empty())
      throw InputError("compare: --sections-a and --sections-b go together (area function CSVs of both surfaces)");
    c.area_function = compare_area_functions(load_area_samples_csv(args.sections_a),
                                             load_area_samples_csv(args.sections_b));
  }
  if (args.json) {
    nlohmann::json j = to_json(c);
    j["recon"] = args.recon;
    j["truth"] = args.truth;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("%-28s %12s %12s %12s %12s %10s\n", "distance (mm)", "mean", "rms", "p95", "max", "samples");
  auto row = [](const char* name, const DistanceStats& d) {
    std::printf("%-28s %12.4f %12.4f %12.4f %12.4f %10d\n", name, d.mean, d.rms, d.p95, d.max, d.samples);
  };
  row("recon -> truth", c.a_to_b);
  row("truth -> recon", c.b_to_a);
  std::printf("%-28s %12.4f %12s %12.4f %12.4f\n", "both directions", c.mean, "", c.p95, c.max);
  std::printf("volume recon %.1f mm3, truth %.1f mm3, error %+.3f %%%s\n", c.a.volume_mm3, c.b.volume_mm3,
              100.0 * c.volume_error, c.a.closed && c.b.closed ? "" : " (a surface is open: volume is not meaningful)");
  std::printf("area   recon %.1f mm2, truth %.1f mm2\n", c.a.area_mm2, c.b.area_mm2);
  if (c.area_function) {
    const AreaFunctionError& e = *c.area_function;
    std::printf("area function: %d samples, mean |error| %.3f mm2 (%.2f %%), max %.3f mm2 (%.2f %%)\n", e.samples,
                e.mean_abs_mm2, 100 * e.mean_rel, e.max_abs_mm2, 100 * e.max_rel);
  }
  return 0;
}

}  // namespace

void register_compare(CLI::App& app, Action& action) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* sub = app.add_subcommand(
      "compare",
      "Compare a reconstructed surface RECON with a reference TRUTH: mean, rms, 95th-percentile and maximum "
      "distance in both directions (dense area-weighted sampling, AABB tree), volumes and volume error, and the "
      "area-function error when --sections-a/--sections-b are given. Exit 0 on success, 2 on bad input.");
  sub->add_option("recon", args->recon, "Reconstructed surface (any mesh format; PLY with labels)")->required();
  sub->add_option("truth", args->truth, "Reference surface")->required();
  sub->add_flag("--json", args->json, "Print the comparison as JSON on stdout");
  sub->add_option("--sections-a", args->sections_a, "Area function CSV (columns s_mm, area_mm2) of RECON");
  sub->add_option("--sections-b", args->sections_b, "Area function CSV (columns s_mm, area_mm2) of TRUTH");
  sub->add_option("--samples-per-mm2", args->samples_per_mm2, "Sampling density on each surface (default 20)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--min-samples", args->min_samples, "Samples per surface at least (default 20000)")
      ->check(CLI::Range(1, 100000000));
  sub->add_option("--seed", args->seed, "Seed of the sampling (default 1)");
  sub->footer("Example:\n  vtrecon compare results/default/cavity.ply meshes/phantom_default/ground_truth_cavity.ply --json");
  sub->callback([args, &action] { action = [args] { return run_compare(*args); }; });
}

}  // namespace vtrecon::tool
