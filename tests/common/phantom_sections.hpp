#pragma once
// Exact sections of a phantom's ground-truth cavity (the cavity mesh cut by planes normal to the phantom midline):
// input for the lofts without slicing or boundary detection, so their own error can be measured (tests, bench).
#include <Eigen/Geometry>
#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/cavity/section.hpp>
#include <vtrecon/geom/slice_mesh.hpp>

namespace vtrecon::test {

inline Plane phantom_plane(const PhantomResult& ph, double s) {
  const Eigen::Matrix3d R = ph.placement.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = ph.placement.topRightCorner<3, 1>();
  Plane p;
  p.origin = R * ph.midline.point(s) + t;
  p.normal = (R * ph.midline.tangent(s)).normalized();
  p.u = (R * ph.midline.lateral()).normalized();
  p.v = p.normal.cross(p.u).normalized();
  return p;
}

// Closed chains of the cut: counter-clockwise ones are outer boundaries, clockwise ones holes of the smallest
// outer boundary containing them. Every edge gets `label`.
inline Section section_from_slice(const PlaneSlice& slice, double s, int label = 0) {
  Section sec;
  sec.plane = slice.plane;
  sec.s = s;
  std::vector<Ring2> outers, holes;
  for (const SlicePolyline& c : slice.chains) {
    if (!c.closed || c.points.size() < 3) continue;
    Ring2 r(c.points.begin(), c.points.end());
    const double a = signed_area(r);
    if (std::abs(a) < 1e-6) continue;
    (a > 0 ? outers : holes).push_back(std::move(r));
  }
  for (Ring2& o : outers) {
    SectionPolygon p;
    p.shape.outer = o;
    p.shape.outer_labels.assign(o.size(), label);
    sec.polygons.push_back(std::move(p));
  }
  for (Ring2& h : holes) {
    int best = -1;
    double best_area = 0;
    for (size_t k = 0; k < outers.size(); ++k)
      if (contains(outers[k], h[0]) && (best < 0 || std::abs(signed_area(outers[k])) < best_area))
        best = static_cast<int>(k), best_area = std::abs(signed_area(outers[k]));
    if (best < 0) continue;
    sec.polygons[best].shape.hole_labels.emplace_back(h.size(), label);
    sec.polygons[best].shape.holes.push_back(std::move(h));
  }
  update_measures(sec);
  return sec;
}

// Planes from s = eps to s = length - eps, `spacing` apart (adjusted to fit exactly).
inline std::vector<Section> phantom_sections(const PhantomResult& ph, double spacing, double eps = 0.01) {
  const double L = ph.midline.length();
  const int n = std::max(2, static_cast<int>(std::round((L - 2 * eps) / spacing)) + 1);
  MeshView view{ph.cavity.V.data(), ph.cavity.num_vertices(), ph.cavity.F.data(), ph.cavity.num_faces()};
  std::vector<Section> out;
  for (int k = 0; k < n; ++k) {
    const double s = eps + (L - 2 * eps) * k / (n - 1);
    SliceResult r = slice_mesh(view, phantom_plane(ph, s));
    Section sec = section_from_slice(r.slice, s);
    sec.index = k;
    if (!sec.polygons.empty()) out.push_back(std::move(sec));
  }
  return out;
}

}  // namespace vtrecon::test
