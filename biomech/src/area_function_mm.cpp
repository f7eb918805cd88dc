#include <vtrecon/biomech/area_function_mm.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include <vtrecon/error.hpp>

namespace vtrecon {

double AreaFunctionMm::area_at(double s) const {
  if (s_mm.empty()) return 0.0;
  if (s <= s_mm.front()) return area_mm2.front();
  if (s >= s_mm.back()) return area_mm2.back();
  const auto it = std::upper_bound(s_mm.begin(), s_mm.end(), s);
  const size_t k = static_cast<size_t>(it - s_mm.begin());
  const double t = (s - s_mm[k - 1]) / (s_mm[k] - s_mm[k - 1]);
  return (1.0 - t) * area_mm2[k - 1] + t * area_mm2[k];
}

double AreaFunctionMm::integral_mm3() const {
  if (s_mm.empty()) return 0.0;
  double v = area_mm2.front() * s_mm.front() + area_mm2.back() * (length_mm - s_mm.back());
  for (size_t k = 1; k < s_mm.size(); ++k) v += 0.5 * (area_mm2[k - 1] + area_mm2[k]) * (s_mm[k] - s_mm[k - 1]);
  return v;
}

double AreaFunctionMm::max_area_mm2() const {
  return area_mm2.empty() ? 0.0 : *std::max_element(area_mm2.begin(), area_mm2.end());
}

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

bool parse_double(const std::string& text, double& out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  char* end = nullptr;
  out = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(out);
}

void validate(AreaFunctionMm& af, const std::string& where) {
  if (af.s_mm.size() < 2) throw InputError(where + ": needs at least 2 sections, found " + std::to_string(af.s_mm.size()));
  if (!(af.s_mm.front() > 0)) throw InputError(where + ": first section centre must be > 0 (it is the centre of the glottal section)");
  for (size_t k = 0; k < af.s_mm.size(); ++k) {
    if (!(af.area_mm2[k] > 0)) {
      throw InputError(where + ": section " + std::to_string(k + 1) + " has area " + std::to_string(af.area_mm2[k]) +
                       "; expected > 0 (a closed tract has no cavity to build)");
    }
    if (k > 0 && !(af.s_mm[k] > af.s_mm[k - 1])) {
      throw InputError(where + ": section positions must increase strictly from glottis to lips (row " +
                       std::to_string(k + 1) + ")");
    }
  }
  const size_t n = af.s_mm.size();
  af.length_mm = af.s_mm[n - 1] + 0.5 * (af.s_mm[n - 1] - af.s_mm[n - 2]);
}

// Story, Titze & Hoffman (1996) Table III, cm^2, uniform sections of 0.396825 cm (glottis -> lips).
constexpr double kStoryDx = 0.396825;
constexpr std::array kStoryA = {0.45, 0.20, 0.26, 0.21, 0.32, 0.30, 0.33, 1.05, 1.12, 0.85, 0.63, 0.39, 0.26, 0.28, 0.23,
                                0.32, 0.29, 0.28, 0.40, 0.66, 1.20, 1.05, 1.62, 2.09, 2.56, 2.78, 2.86, 3.02, 3.75, 4.60,
                                5.09, 6.02, 6.55, 6.29, 6.27, 5.94, 5.28, 4.70, 3.87, 4.13, 4.25, 4.27, 4.69, 5.03};
constexpr std::array kStoryI = {0.33, 0.30, 0.36, 0.34, 0.68, 0.50, 2.43, 3.15, 2.66, 2.49, 3.39, 3.80, 3.78, 4.35,
                                4.50, 4.43, 4.68, 4.52, 4.15, 4.09, 3.51, 2.95, 2.03, 1.66, 1.38, 1.05, 0.60, 0.35,
                                0.32, 0.12, 0.10, 0.16, 0.25, 0.24, 0.38, 0.28, 0.36, 0.65, 1.58, 2.05, 2.01, 1.58};
constexpr std::array kStoryU = {0.40, 0.38, 0.28, 0.43, 0.55, 1.72, 2.91, 2.88, 2.37, 2.10, 3.63, 5.86,
                                5.63, 5.43, 4.80, 4.56, 4.29, 3.63, 3.37, 3.16, 3.31, 3.22, 2.33, 2.07,
                                2.07, 1.52, 0.74, 0.23, 0.15, 0.22, 0.22, 0.37, 0.60, 0.76, 0.86, 1.82,
                                2.35, 2.55, 3.73, 5.47, 4.46, 2.39, 1.10, 0.77, 0.41, 0.86};

template <size_t N>
AreaFunctionMm story(const std::array<double, N>& cm2, const std::string& name) {
  AreaFunctionMm af;
  af.name = name;
  for (size_t k = 0; k < N; ++k) {
    af.s_mm.push_back((k + 0.5) * kStoryDx * 10.0);
    af.area_mm2.push_back(cm2[k] * 100.0);
  }
  af.length_mm = N * kStoryDx * 10.0;
  return af;
}

}  // namespace

AreaFunctionMm load_area_function_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open area-function CSV");
  std::string line;
  int line_no = 0;
  double x_scale = 0, a_scale = 0;
  AreaFunctionMm af;
  af.name = file.stem().string();
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto comma = t.find(',');
    if (comma == std::string::npos || t.find(',', comma + 1) != std::string::npos) {
      throw InputError(file.string() + ":" + std::to_string(line_no) + ": expected two comma-separated columns, found \"" +
                       t + "\"");
    }
    const std::string c0 = trim(t.substr(0, comma)), c1 = trim(t.substr(comma + 1));
    if (x_scale == 0) {
      static const std::vector<std::pair<std::string, double>> xs = {
          {"x_cm_from_glottis", 10.0}, {"x_cm", 10.0}, {"s_cm", 10.0}, {"x_mm", 1.0}, {"s_mm", 1.0}};
      static const std::vector<std::pair<std::string, double>> as = {{"area_cm2", 100.0}, {"area_mm2", 1.0}};
      for (const auto& [n, f] : xs) if (c0 == n) x_scale = f;
      for (const auto& [n, f] : as) if (c1 == n) a_scale = f;
      if (x_scale == 0 || a_scale == 0) {
        throw InputError(file.string() + ":" + std::to_string(line_no) + ": header \"" + t +
                         "\" not understood; expected \"x_cm_from_glottis,area_cm2\" (or x_cm|s_cm|x_mm|s_mm and "
                         "area_cm2|area_mm2)");
      }
      continue;
    }
    double x, a;
    if (!parse_double(c0, x) || !parse_double(c1, a)) {
      throw InputError(file.string() + ":" + std::to_string(line_no) + ": expected two numbers, found \"" + t + "\"");
    }
    af.s_mm.push_back(x * x_scale);
    af.area_mm2.push_back(a * a_scale);
  }
  if (x_scale == 0) throw InputError(file.string() + ": empty area-function CSV (no header, no rows)");
  validate(af, file.string());
  return af;
}

std::vector<std::string> area_function_preset_names() { return {"a", "i", "u"}; }

AreaFunctionMm area_function_preset(const std::string& name) {
  if (name == "a") return story(kStoryA, "a");
  if (name == "i") return story(kStoryI, "i");
  if (name == "u") return story(kStoryU, "u");
  throw InputError("unknown vowel preset \"" + name + "\"; expected one of: a, i, u (or give --areafunction FILE)");
}

AreaFunctionMm blend_area_functions(const AreaFunctionMm& from, const AreaFunctionMm& to, double w) {
  if (!(w >= 0.0 && w <= 1.0)) throw InputError("blend weight must be in [0, 1], found " + std::to_string(w));
  AreaFunctionMm af;
  af.length_mm = (1.0 - w) * from.length_mm + w * to.length_mm;
  const size_t n = std::max(from.s_mm.size(), to.s_mm.size());
  for (size_t k = 0; k < n; ++k) {
    const double xi = (k + 0.5) / static_cast<double>(n);
    af.s_mm.push_back(xi * af.length_mm);
    af.area_mm2.push_back((1.0 - w) * from.area_at(xi * from.length_mm) + w * to.area_at(xi * to.length_mm));
  }
  af.name = from.name + "->" + to.name;
  return af;
}

}  // namespace vtrecon
