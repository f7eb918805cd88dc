#include <vtrecon/cavity/find_stretches.hpp>

#include <cmath>
#include <limits>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>

namespace vtrecon {

std::vector<PlaneRun> find_stretches(std::span<const Section> sections, int min_planes, int max_skipped) {
  std::vector<PlaneRun> raw;
  const int n = static_cast<int>(sections.size());
  for (int i = 0; i < n;) {
    if (sections[i].polygons.empty()) {
      ++i;
      continue;
    }
    int j = i;
    while (j < n && !sections[j].polygons.empty()) ++j;
    raw.push_back({i, j - 1});
    i = j;
  }
  std::vector<PlaneRun> merged;
  for (const PlaneRun& r : raw)
    if (!merged.empty() && r.first - merged.back().last - 1 <= std::max(0, max_skipped)) merged.back().last = r.last;
    else merged.push_back(r);
  std::vector<PlaneRun> runs;
  for (const PlaneRun& r : merged) {
    int planes = 0;
    for (int i = r.first; i <= r.last; ++i) planes += sections[i].polygons.empty() ? 0 : 1;
    if (planes >= std::max(1, min_planes)) runs.push_back(r);
  }
  return runs;
}

TriMesh crop_to_stretch(const TriMesh& reference, std::span<const Section> sections, const PlaneRun& run,
                        double radius) {
  const int n = static_cast<int>(sections.size());
  if (run.first < 0 || run.last >= n || run.first > run.last)
    throw InputError("crop_to_stretch: plane range " + std::to_string(run.first) + ".." + std::to_string(run.last) +
                     " is outside the " + std::to_string(n) + " sections");
  if (!(radius > 0)) throw InputError("crop_to_stretch: radius must be positive");
  // Half the distance to the neighbouring planes along the grid: a face farther than that from its nearest plane
  // lies beyond the ends of the grid.
  std::vector<double> half(n, std::numeric_limits<double>::infinity());
  for (int i = 0; i < n; ++i) {
    double d = std::numeric_limits<double>::infinity();
    if (i > 0) d = std::min(d, (sections[i].plane.origin - sections[i - 1].plane.origin).norm());
    if (i + 1 < n) d = std::min(d, (sections[i].plane.origin - sections[i + 1].plane.origin).norm());
    if (std::isfinite(d)) half[i] = 0.5 * d;
  }
  std::vector<int> keep;
  for (int f = 0; f < reference.num_faces(); ++f) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) c += reference.V.row(reference.F(f, k)).transpose();
    c /= 3.0;
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      if ((c - sections[i].plane.origin).norm() > radius) continue;
      const double d = std::abs(sections[i].plane.signed_distance(c));
      if (d < best_d) best_d = d, best = i;
    }
    if (best >= run.first && best <= run.last && best_d <= half[best]) keep.push_back(f);
  }
  TriMesh out;
  out.name = reference.name + "_stretch";
  std::vector<int> map(reference.num_vertices(), -1);
  int nv = 0;
  for (int f : keep)
    for (int k = 0; k < 3; ++k)
      if (map[reference.F(f, k)] < 0) map[reference.F(f, k)] = nv++;
  out.V.resize(nv, 3);
  for (int v = 0; v < reference.num_vertices(); ++v)
    if (map[v] >= 0) out.V.row(map[v]) = reference.V.row(v);
  out.F.resize(static_cast<int>(keep.size()), 3);
  const bool labelled = reference.labels.size() == reference.num_faces();
  if (labelled) out.labels.resize(static_cast<int>(keep.size()));
  for (size_t i = 0; i < keep.size(); ++i) {
    for (int k = 0; k < 3; ++k) out.F(static_cast<int>(i), k) = map[reference.F(keep[i], k)];
    if (labelled) out.labels(static_cast<int>(i)) = reference.labels(keep[i]);
  }
  return out;
}

StretchComparison compare_stretch(const TriMesh& stretch, const TriMesh& reference, std::span<const Section> sections,
                                  const PlaneRun& run, double radius, const CompareOptions& options) {
  if (reference.num_faces() == 0) throw InputError("compare_stretch: the reference mesh is empty");
  TriMesh walls;
  walls.V = stretch.V;
  std::vector<int> keep;
  for (int f = 0; f < stretch.num_faces(); ++f) {
    const int l = stretch.has_labels() ? stretch.labels(f) : surface_label::unknown;
    if (l != surface_label::inlet && l != surface_label::outlet && l != surface_label::cap) keep.push_back(f);
  }
  if (keep.empty()) throw InputError("compare_stretch: the stretch surface has no wall or bridge faces");
  walls.F.resize(static_cast<int>(keep.size()), 3);
  for (size_t i = 0; i < keep.size(); ++i) walls.F.row(static_cast<int>(i)) = stretch.F.row(keep[i]);
  StretchComparison c;
  const TriMesh cropped = crop_to_stretch(reference, sections, run, radius);
  c.reference_faces_in_range = cropped.num_faces();
  if (cropped.num_faces() == 0) return c;
  c.stretch_to_reference = compare_surfaces(walls, cropped, options).a_to_b;
  c.reference_to_stretch = compare_surfaces(stretch, cropped, options).b_to_a;
  return c;
}

double volume_by_sections(std::span<const double> s_mm, std::span<const double> area_mm2) {
  if (s_mm.size() != area_mm2.size())
    throw InputError("volume_by_sections: " + std::to_string(s_mm.size()) + " positions but " +
                     std::to_string(area_mm2.size()) + " areas");
  double v = 0;
  for (size_t i = 1; i < s_mm.size(); ++i) v += 0.5 * (area_mm2[i] + area_mm2[i - 1]) * (s_mm[i] - s_mm[i - 1]);
  return v;
}

}  // namespace vtrecon
