#include <vtrecon/acoustics/compare_1d_3d.hpp>

#include <algorithm>
#include <ostream>

#include <vtrecon/acoustics/plot_transfer_comparison.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon::acoustics {

Comparison1d3d compare_with_1d(const AreaFunction& af, const Analysis3dResult& r, const Analysis3dOptions& o) {
  validate(af);
  if (o.solver.outlet == OutletCondition::rigid)
    throw InputError("acoustics3d --compare-1d: the 1D model has no rigid (closed) lip end; use --outlet zero or baffle");
  Comparison1d3d c;
  c.model = TubeModelOptions::lossless(o.solver.outlet == OutletCondition::zero ? Radiation::open_end
                                                                                : Radiation::piston_baffle);
  c.model.yielding_walls = o.solver.wall == WallCondition::impedance;
  c.model.air = o.solver.air;
  c.model.wall = o.solver.wall_constants;
  c.model.radiation_distance = o.solver.radiation_distance;
  for (const auto& x : r.sweep.response) {
    c.one_d.frequency.push_back(x.frequency);
    c.one_d.response.push_back(evaluate_tract(af, c.model, x.frequency));
  }
  FormantOptions fo;
  fo.count = o.formants.count;
  fo.f_min = std::max(10.0, o.formants.f_min);
  fo.f_max = o.f_max;
  c.one_d_formants = find_formants(af, c.model, fo);
  const size_t n = std::min(c.one_d_formants.formants.size(), r.formants.formants.size());
  for (size_t k = 0; k < n; ++k)
    c.difference.push_back(r.formants.formants[k].frequency / c.one_d_formants.formants[k].frequency - 1.0);
  return c;
}

nlohmann::json to_json(const Comparison1d3d& c, const Analysis3dResult& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (size_t k = 0; k < c.difference.size(); ++k)
    rows.push_back({{"formant", std::string(1, 'F').append(std::to_string(k + 1))},
                    {"frequency_3d_Hz", r.formants.formants[k].frequency},
                    {"frequency_1d_Hz", c.one_d_formants.formants[k].frequency},
                    {"difference_percent", 100 * c.difference[k]},
                    {"bandwidth_3d_Hz", r.formants.formants[k].bandwidth},
                    {"bandwidth_1d_Hz", c.one_d_formants.formants[k].bandwidth}});
  return {{"model_1d",
           {{"radiation", to_string(c.model.radiation)},
            {"yielding_walls", c.model.yielding_walls},
            {"viscous", c.model.viscous},
            {"heat_conduction", c.model.heat_conduction}}},
          {"formants", rows}};
}

void write_comparison_outputs(const Comparison1d3d& c, const Analysis3dResult& r, const std::filesystem::path& out) {
  std::filesystem::create_directories(out);
  write_file_atomic(out / "comparison_1d_3d.json", [&](std::ostream& o) { o << to_json(c, r).dump(2) << '\n'; });
  TransferCurve one{"1D transmission line", c.one_d, {}, {0.8, 0.2, 0.1}};
  for (const auto& f : c.one_d_formants.formants) one.formants.push_back(f.frequency);
  TransferCurve three{"3D Helmholtz (order " + std::to_string(r.system.mesh.order) + ")", to_transfer_function(r.sweep),
                      {}, {0.1, 0.25, 0.7}};
  for (const auto& f : r.formants.formants) three.formants.push_back(f.frequency);
  SpectrumPlotOptions po;
  po.title = "1D vs 3D: " + r.system.mesh.name;
  po.dynamic_range = 70;
  plot_transfer_comparison_png({one, three}, FormantQuantity::u_lips, out / "comparison_1d_3d.png", po);
}

}  // namespace vtrecon::acoustics
