// vtrecon sequence, stage 3: the time series, read back from the frames' files: area_functions.csv and its heat
// map, formants.csv (1D model) and the formant tracks, utterance.wav (time-domain line analog), topology events.
#include <spdlog/spdlog.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "sequence_run.hpp"
#include <vtrecon/acoustics/find_formants.hpp>
#include <vtrecon/acoustics/synthesize_utterance.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>
#include <vtrecon/viewer_offscreen/plot_time_series.hpp>

namespace vtrecon::tool {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Rows {
  std::vector<double> s, area;
  std::vector<int> polygons, leaked;
};

// The frame's own area_function.csv (written by stage 1).
Rows read_rows(const fs::path& csv) {
  std::ifstream in(csv);
  if (!in) throw RunError(csv.string() + ": cannot read");
  std::string line;
  std::getline(in, line);
  if (line.rfind("s_mm,area_mm2,total_area_mm2,polygons,perimeter_mm,leaked", 0) != 0)
    throw RunError(csv.string() + ": unexpected header '" + line + "'");
  Rows r;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string c[6];
    for (auto& x : c) std::getline(ss, x, ',');
    r.s.push_back(std::stod(c[0]));
    r.area.push_back(std::stod(c[1]));
    r.polygons.push_back(std::stoi(c[3]));
    r.leaked.push_back(std::stoi(c[5]));
  }
  return r;
}

// Relative RMS difference of two frames' areas at the same planes; NaN when the plane counts differ.
double area_difference(const Rows& a, const Rows& b) {
  if (a.area.size() != b.area.size() || a.area.empty()) return kNaN;
  double d = 0, n = 0;
  for (size_t i = 0; i < a.area.size(); ++i) {
    d += (a.area[i] - b.area[i]) * (a.area[i] - b.area[i]);
    n += a.area[i] * a.area[i];
  }
  return n > 0 ? std::sqrt(d / n) : kNaN;
}

std::string csv_number(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

struct Series {
  std::vector<int> frames;
  std::vector<double> times;
  std::vector<Rows> rows;
};

json write_area_series(const Series& s, const SequenceRunOptions& o, std::vector<std::string>& files) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "frame,time_s,s_mm,area_mm2,polygons,leaked\n";
  AreaOverTime heat;
  json topology = json::array(), diffs = json::array();
  for (size_t i = 0; i < s.frames.size(); ++i) {
    const Rows& r = s.rows[i];
    for (size_t p = 0; p < r.s.size(); ++p)
      csv << s.frames[i] << ',' << s.times[i] << ',' << r.s[p] << ',' << r.area[p] << ',' << r.polygons[p] << ','
          << r.leaked[p] << '\n';
    heat.time_s.push_back(s.times[i]);
    heat.s_mm.push_back(r.s);
    heat.area_mm2.push_back(r.area);
    if (i == 0) continue;
    const Rows& q = s.rows[i - 1];
    diffs.push_back(area_difference(q, r));
    json changed = json::array();
    for (size_t p = 0; p < r.polygons.size() && p < q.polygons.size(); ++p)
      if (r.polygons[p] != q.polygons[p]) changed.push_back({{"plane", p}, {"polygons_before", q.polygons[p]},
                                                             {"polygons_after", r.polygons[p]}});
    if (!changed.empty()) topology.push_back({{"frame", s.frames[i]}, {"planes", changed}});
  }
  write_file_atomic(o.out / "area_functions.csv", [&](std::ostream& f) { f << csv.str(); });
  files.push_back("area_functions.csv");
  if (!s.frames.empty()) {
    write_png(plot_area_heat_map(heat), o.out / "area_heat_map.png");
    files.push_back("area_heat_map.png");
  }
  return {{"topology_events", topology}, {"area_difference_to_previous", diffs}};
}

// F1..F5, B1..B5 per frame and the smoothness figure: the largest F1/F2 change between consecutive frames whose
// area functions differ by less than 2 %.
json write_formants(const Series& s, const SequenceRunOptions& o, const json& diffs,
                    std::vector<acoustics::UtteranceFrame>& utterance, std::vector<std::string>& files) {
  std::ostringstream csv;
  csv << "frame,time_s,F1_Hz,F2_Hz,F3_Hz,F4_Hz,F5_Hz,B1_Hz,B2_Hz,B3_Hz,B4_Hz,B5_Hz\n";
  std::vector<std::vector<double>> tracks(5, std::vector<double>(s.frames.size(), kNaN));
  const acoustics::TubeModelOptions model;
  acoustics::FormantOptions fo;
  fo.count = 5;
  for (size_t i = 0; i < s.frames.size(); ++i) {
    const fs::path file = o.out / frame_dir(s.frames[i]) / "area_function.csv";
    const acoustics::AreaFunction af = acoustics::read_area_function_csv(file);
    utterance.push_back({s.times[i], af});
    const acoustics::FormantResult fr = acoustics::find_formants(af, model, fo);
    csv << s.frames[i] << ',' << csv_number(s.times[i]);
    for (int k = 0; k < 5; ++k) {
      const bool has = k < static_cast<int>(fr.formants.size());
      tracks[static_cast<size_t>(k)][i] = has ? fr.formants[static_cast<size_t>(k)].frequency : kNaN;
      csv << ',' << csv_number(tracks[static_cast<size_t>(k)][i]);
    }
    for (int k = 0; k < 5; ++k)
      csv << ',' << csv_number(k < static_cast<int>(fr.formants.size()) ? fr.formants[static_cast<size_t>(k)].bandwidth : kNaN);
    csv << '\n';
  }
  write_file_atomic(o.out / "formants.csv", [&](std::ostream& f) { f << csv.str(); });
  files.push_back("formants.csv");
  write_png(plot_formant_tracks(s.times, tracks), o.out / "formant_tracks.png");
  files.push_back("formant_tracks.png");
  double worst = 0, worst_all = 0, worst_area = 0;
  int worst_frame = -1, compared = 0;
  for (size_t i = 1; i < s.frames.size(); ++i) {
    const double d = diffs[i - 1].is_number() ? diffs[i - 1].get<double>() : kNaN;
    for (int k = 0; k < 2; ++k) {
      const double a = tracks[static_cast<size_t>(k)][i - 1], b = tracks[static_cast<size_t>(k)][i];
      const double jump = std::abs(b - a) / a;
      if (!std::isfinite(jump)) continue;
      worst_all = std::max(worst_all, jump);
      if (d < 0.02 && jump > worst) worst = jump, worst_frame = s.frames[i];
    }
    if (d < 0.02) ++compared;
    if (std::isfinite(d)) worst_area = std::max(worst_area, d);
  }
  return {{"max_F1_F2_jump_percent", 100 * worst}, {"at_frame", worst_frame}, {"pairs_compared", compared},
          {"criterion", "consecutive frames whose area functions differ by < 2 % (relative RMS)"},
          {"smooth", worst <= 0.05}, {"max_F1_F2_jump_percent_any_pair", 100 * worst_all},
          {"max_area_difference_percent", 100 * worst_area}};
}

json write_utterance(const std::vector<acoustics::UtteranceFrame>& frames, const SequenceRunOptions& o,
                     std::vector<std::string>& files) {
  const acoustics::UtteranceOptions uo;
  const acoustics::UtteranceResult u = acoustics::synthesize_utterance(frames, uo);
  acoustics::write_wav(u.samples, u.sample_rate, o.out / "utterance.wav");
  files.push_back("utterance.wav");
  return {{"file", "utterance.wav"}, {"sample_rate_Hz", u.sample_rate}, {"internal_rate_Hz", u.internal_rate},
          {"sections", u.sections}, {"max_cfl", u.max_cfl}, {"duration_s", u.duration_s},
          {"movement_begin_s", u.movement_begin_s}, {"hold_start_s", uo.hold_start_s}, {"hold_end_s", uo.hold_end_s},
          {"f0_Hz", uo.glottis.f0}, {"pascal_per_unit", u.scale},
          {"model", "time-domain transmission-line analog (staggered grid), Rosenberg source, R||L lips"}};
}

}  // namespace

json run_series_stage(const std::vector<FrameState>& frames, const SequenceRunOptions& o, RunManifest& manifest) {
  Series s;
  for (const FrameState& f : frames) {
    if (!f.ok) continue;
    s.frames.push_back(f.index);
    s.times.push_back(f.time_s);
    s.rows.push_back(read_rows(o.out / frame_dir(f.index) / "area_function.csv"));
  }
  std::vector<std::string> files;
  json j = write_area_series(s, o, files);
  if (o.acoustics && !s.frames.empty()) {
    std::vector<acoustics::UtteranceFrame> utterance;
    j["formant_smoothness"] = write_formants(s, o, j["area_difference_to_previous"], utterance, files);
    j["utterance"] = write_utterance(utterance, o, files);
  }
  manifest.record_files("series", files);
  return j;
}

}  // namespace vtrecon::tool
