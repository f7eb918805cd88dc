#include <vtrecon/acoustics/area_function.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <vtrecon/error.hpp>

namespace vtrecon::acoustics {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double parse_number(const std::string& cell, const std::filesystem::path& file, int row, const std::string& column) {
  try {
    size_t used = 0;
    const double v = std::stod(cell, &used);
    if (used != cell.size()) throw std::invalid_argument("trailing characters");
    return v;
  } catch (const std::exception&) {
    throw InputError(file.string() + ": row " + std::to_string(row) + ", column '" + column + "': '" + cell +
                     "' is not a number");
  }
}

}  // namespace

double AreaFunction::total_length() const {
  double s = 0.0;
  for (double l : length) s += l;
  return s;
}

double AreaFunction::volume() const {
  double v = 0.0;
  for (size_t k = 0; k < area.size() && k < length.size(); ++k) v += area[k] * length[k];
  return v;
}

double AreaFunction::perimeter_of(int k) const {
  if (!perimeter.empty()) return perimeter[static_cast<size_t>(k)];
  return 2.0 * std::sqrt(std::numbers::pi * area[static_cast<size_t>(k)]);
}

void validate(const AreaFunction& af) {
  const std::string where = af.source.empty() ? std::string("area function") : af.source;
  if (af.area.size() != af.length.size())
    throw InputError(where + ": " + std::to_string(af.area.size()) + " areas but " +
                     std::to_string(af.length.size()) + " lengths; expected one length per segment");
  if (af.area.size() < 2)
    throw InputError(where + ": " + std::to_string(af.area.size()) +
                     " segment(s); an area function needs at least two segments (glottis to lips)");
  for (size_t k = 0; k < af.area.size(); ++k) {
    if (!std::isfinite(af.area[k]) || af.area[k] <= 0.0)
      throw InputError(where + ": segment " + std::to_string(k + 1) + " has area " + std::to_string(af.area[k]) +
                       " m^2; expected a finite area > 0");
    if (!std::isfinite(af.length[k]) || af.length[k] <= 0.0)
      throw InputError(where + ": segment " + std::to_string(k + 1) + " has length " +
                       std::to_string(af.length[k]) + " m; expected a finite length > 0");
  }
  if (!af.perimeter.empty()) {
    if (af.perimeter.size() != af.area.size())
      throw InputError(where + ": " + std::to_string(af.perimeter.size()) + " perimeters for " +
                       std::to_string(af.area.size()) + " segments");
    for (size_t k = 0; k < af.perimeter.size(); ++k)
      if (!std::isfinite(af.perimeter[k]) || af.perimeter[k] <= 0.0)
        throw InputError(where + ": segment " + std::to_string(k + 1) + " has perimeter " +
                         std::to_string(af.perimeter[k]) + " m; expected a finite perimeter > 0");
  }
}

AreaFunction read_area_function_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open the area-function CSV");
  std::string line;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    if (trim(line).empty()) continue;
    header = split_csv(line);
    break;
  }
  if (header.empty()) throw InputError(file.string() + ": empty file; expected a header line");
  if (!header.empty() && header[0].size() >= 3 && static_cast<unsigned char>(header[0][0]) == 0xEF)
    header[0] = header[0].substr(3);  // UTF-8 byte-order mark

  enum class Kind { reference, sections } kind;
  // Column indices; the sections format is matched by column name (reconstructions add columns of their own).
  auto column = [&](const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  };
  int cx = 0, ca = 1, cp = -1, cl = -1;
  if (header.size() == 2 && header[0] == "x_cm_from_glottis" && header[1] == "area_cm2") {
    kind = Kind::reference;
  } else if (column("s_mm") >= 0 && column("area_mm2") >= 0) {
    kind = Kind::sections;
    cx = column("s_mm");
    ca = column("area_mm2");
    cp = column("perimeter_mm");
    cl = column("leaked");
  } else {
    throw InputError(file.string() + ": unknown header '" + line +
                     "'; expected 'x_cm_from_glottis,area_cm2' or columns s_mm, area_mm2 [, perimeter_mm, leaked]");
  }
  const size_t ncol = header.size();

  std::vector<double> x, a, p;
  int row = 1, dropped = 0;
  while (std::getline(in, line)) {
    ++row;
    if (trim(line).empty()) continue;
    const auto cells = split_csv(line);
    if (cells.size() != ncol)
      throw InputError(file.string() + ": row " + std::to_string(row) + " has " + std::to_string(cells.size()) +
                       " columns; expected " + std::to_string(ncol));
    // A plane where the reconstruction leaked has no area; its neighbours' cells take over its length.
    if (cl >= 0 && parse_number(cells[cl], file, row, "leaked") != 0.0) {
      ++dropped;
      continue;
    }
    const double xv = parse_number(cells[cx], file, row, header[cx]);
    const double av = parse_number(cells[ca], file, row, header[ca]);
    if (!std::isfinite(xv))
      throw InputError(file.string() + ": row " + std::to_string(row) + ", " + header[cx] + " = " + cells[cx] +
                       "; expected a finite position");
    if (!std::isfinite(av) || av <= 0.0)
      throw InputError(file.string() + ": row " + std::to_string(row) + ", " + header[ca] + " = " + cells[ca] +
                       "; expected a finite area > 0");
    if (!x.empty() && !(xv > x.back()))
      throw InputError(file.string() + ": row " + std::to_string(row) + ", " + header[cx] + " = " + cells[cx] +
                       " does not increase (previous row: " + std::to_string(x.back()) +
                       "); positions must increase strictly from the glottis to the lips");
    x.push_back(xv);
    a.push_back(av);
    if (cp >= 0) {
      const double pv = parse_number(cells[cp], file, row, header[cp]);
      if (!std::isfinite(pv) || pv <= 0.0)
        throw InputError(file.string() + ": row " + std::to_string(row) + ", perimeter_mm = " + cells[cp] +
                         "; expected a finite perimeter > 0");
      p.push_back(pv);
    }
  }
  if (x.size() < 2)
    throw InputError(file.string() + ": " + std::to_string(x.size()) + " usable data row(s)" +
                     (dropped ? " (" + std::to_string(dropped) + " leaked planes skipped)" : std::string()) +
                     "; an area function needs at least two sections");

  if (kind == Kind::sections) {
    AreaFunction af = sections_to_area_function(x, a, p, file.string());
    af.dropped_sections = dropped;
    return af;
  }

  AreaFunction af;
  af.source = file.string();
  const size_t n = x.size();
  std::vector<double> b(n + 1);
  for (size_t k = 1; k < n; ++k) b[k] = 0.5 * (x[k - 1] + x[k]);
  b[0] = x[0] - (b[1] - x[0]);
  b[n] = x[n - 1] + (x[n - 1] - b[n - 1]);
  for (size_t k = 0; k < n; ++k) {
    af.length.push_back((b[k + 1] - b[k]) * 1e-2);
    af.area.push_back(a[k] * 1e-4);
  }
  validate(af);
  return af;
}

AreaFunction sections_to_area_function(const std::vector<double>& s_mm, const std::vector<double>& area_mm2,
                                       const std::vector<double>& perimeter_mm, const std::string& source) {
  if (s_mm.size() != area_mm2.size())
    throw InputError(source + ": " + std::to_string(s_mm.size()) + " positions but " +
                     std::to_string(area_mm2.size()) + " areas");
  if (!perimeter_mm.empty() && perimeter_mm.size() != s_mm.size())
    throw InputError(source + ": " + std::to_string(perimeter_mm.size()) + " perimeters for " +
                     std::to_string(s_mm.size()) + " sections");
  const size_t n = s_mm.size();
  if (n < 2)
    throw InputError(source + ": " + std::to_string(n) +
                     " section(s); an area function needs at least two sections (glottis to lips)");
  for (size_t k = 0; k < n; ++k) {
    if (!std::isfinite(s_mm[k]))
      throw InputError(source + ": section " + std::to_string(k + 1) + " has s = " + std::to_string(s_mm[k]) +
                       " mm; expected a finite position");
    if (k > 0 && !(s_mm[k] > s_mm[k - 1]))
      throw InputError(source + ": section " + std::to_string(k + 1) + " has s = " + std::to_string(s_mm[k]) +
                       " mm, not above the previous " + std::to_string(s_mm[k - 1]) +
                       " mm; positions must increase strictly from the glottis to the lips");
  }
  AreaFunction af;
  af.source = source;
  for (size_t k = 0; k < n; ++k) {
    const double lo = k == 0 ? s_mm[0] : 0.5 * (s_mm[k - 1] + s_mm[k]);
    const double hi = k + 1 == n ? s_mm[n - 1] : 0.5 * (s_mm[k] + s_mm[k + 1]);
    af.length.push_back((hi - lo) * 1e-3);
    af.area.push_back(area_mm2[k] * 1e-6);
    if (!perimeter_mm.empty()) af.perimeter.push_back(perimeter_mm[k] * 1e-3);
  }
  validate(af);
  return af;
}

AreaFunction sections_to_area_function(const std::vector<Section>& sections) {
  std::vector<double> s, a, p;
  bool have_perimeter = true;
  for (const auto& sec : sections) {
    s.push_back(sec.s);
    a.push_back(sec.area);
    double per = 0.0;
    for (const auto& poly : sec.polygons) per += poly.perimeter;
    if (!(per > 0.0)) have_perimeter = false;
    p.push_back(per);
  }
  if (!have_perimeter) p.clear();
  return sections_to_area_function(s, a, p, "reconstruction sections");
}

AreaFunction resample_area_function(const AreaFunction& af, int n) {
  validate(af);
  if (n < 2) throw InputError("resample_area_function: n = " + std::to_string(n) + "; expected n >= 2");
  const double total = af.total_length();
  const double dl = total / n;
  AreaFunction out;
  out.source = af.source;
  out.dropped_sections = af.dropped_sections;
  std::vector<double> edges(af.size() + 1, 0.0);
  for (int k = 0; k < af.size(); ++k) edges[k + 1] = edges[k] + af.length[k];
  int k = 0;
  for (int i = 0; i < n; ++i) {
    const double lo = i * dl, hi = (i + 1 == n) ? total : (i + 1) * dl;
    double va = 0.0, vp = 0.0;
    while (k > 0 && edges[k] > lo) --k;
    for (int j = k; j < af.size() && edges[j] < hi; ++j) {
      const double ov = std::min(hi, edges[j + 1]) - std::max(lo, edges[j]);
      if (ov <= 0.0) continue;
      va += ov * af.area[j];
      vp += ov * af.perimeter_of(j);
      k = j;
    }
    out.length.push_back(hi - lo);
    out.area.push_back(va / (hi - lo));
    if (!af.perimeter.empty()) out.perimeter.push_back(vp / (hi - lo));
  }
  validate(out);
  return out;
}

AreaFunction uniform_tube(double length, double area, int n) {
  if (n < 2) throw InputError("uniform_tube: n = " + std::to_string(n) + "; expected n >= 2");
  AreaFunction af;
  af.source = "uniform tube";
  for (int k = 0; k < n; ++k) {
    af.length.push_back(length / n);
    af.area.push_back(area);
  }
  validate(af);
  return af;
}

}  // namespace vtrecon::acoustics
