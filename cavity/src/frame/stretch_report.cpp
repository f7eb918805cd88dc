#include <vtrecon/cavity/stretch_report.hpp>

#include <vtrecon/cavity/certify_surface.hpp>

namespace vtrecon {

namespace {

nlohmann::json distance_json(const DistanceStats& d) {
  return nlohmann::json{{"samples", d.samples}, {"mean_mm", d.mean}, {"rms_mm", d.rms}, {"p95_mm", d.p95},
                        {"max_mm", d.max}};
}

}  // namespace

nlohmann::json stretch_report_json(const Stretch& st, std::size_t index, bool longest) {
  const PlaneRun run{st.first_plane, st.last_plane};
  nlohmann::json j = {{"index", index},         {"first_plane", st.first_plane}, {"last_plane", st.last_plane},
                      {"planes", run.size()},   {"s_begin_mm", st.s_begin},      {"s_end_mm", st.s_end},
                      {"longest", longest},     {"certified", st.certified()}};
  if (!st.loft_error.empty()) j["loft_error"] = st.loft_error;
  if (st.untrimmed_first_plane >= 0)
    j["trimmed_from"] = {{"first_plane", st.untrimmed_first_plane}, {"last_plane", st.untrimmed_last_plane},
                         {"problem", st.untrimmed_problem}};
  if (st.certification) j["surface"] = to_json(*st.certification);
  return j;
}

nlohmann::json to_json(const StretchComparison& c) {
  return {{"reference_faces_in_range", c.reference_faces_in_range},
          {"stretch_to_reference", distance_json(c.stretch_to_reference)},
          {"reference_to_stretch", distance_json(c.reference_to_stretch)}};
}

}  // namespace vtrecon
