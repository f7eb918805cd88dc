#include <vtrecon/viewer_offscreen/render_scene.hpp>

#include <algorithm>
#include <cmath>

#include <vtrecon/mesh/labels.hpp>

namespace vtrecon {

namespace {
void extend(Eigen::AlignedBox3d& b, const TriMesh& m) {
  for (int i = 0; i < m.num_vertices(); ++i) b.extend(m.V.row(i).transpose());
}
}  // namespace

Eigen::AlignedBox3d scene_bounds(const Scene& scene, const TriMesh* cavity) {
  Eigen::AlignedBox3d b;
  for (const Articulator& a : scene.articulators) extend(b, a.mesh);
  if (cavity) extend(b, *cavity);
  return b;
}

RenderInput scene_render_input(const Scene& scene, const TriMesh* cavity, std::span<const Plane> planes,
                               std::span<const Section> sections, const SceneStyle& style) {
  RenderInput in;
  if (style.articulators)
    for (const Articulator& a : scene.articulators) {
      MeshDraw d;
      d.mesh = &a.mesh;
      d.color = role_color(a.role);
      d.opacity = std::clamp(style.articulator_opacity, 0.0, 1.0);
      in.meshes.push_back(std::move(d));
    }
  if (cavity) {
    MeshDraw d;
    d.mesh = cavity;
    d.color = palette::cavity;
    d.opacity = std::clamp(style.cavity_opacity, 0.0, 1.0);
    if (style.cavity_labels && cavity->has_labels()) {
      d.face_colors.resize(cavity->num_faces(), palette::cavity);
      for (int f = 0; f < cavity->num_faces(); ++f) {
        const int l = cavity->labels(f);
        if (l == surface_label::bridge) d.face_colors[f] = palette::bridge;
        else if (l == surface_label::inlet) d.face_colors[f] = palette::inlet;
        else if (l == surface_label::outlet) d.face_colors[f] = palette::outlet;
      }
    }
    in.meshes.push_back(std::move(d));
  }

  // A plane without a section of its own is drawn as large as the scene is across it.
  const Eigen::AlignedBox3d box = scene_bounds(scene, cavity);
  const double default_half = box.isEmpty() ? 20.0 : 0.25 * box.sizes().norm();
  auto add_plane = [&](const Plane& p, const Section* s) {
    PlaneDraw d;
    d.plane = p;
    d.opacity = style.plane_opacity;
    d.half_u = d.half_v = default_half;
    if (s && !s->polygons.empty()) {
      double hu = 0, hv = 0;
      for (const SectionPolygon& sp : s->polygons)
        for (const Point2& q : sp.shape.outer) {
          hu = std::max(hu, std::abs(q.x()));
          hv = std::max(hv, std::abs(q.y()));
        }
      d.half_u = std::max(1.25 * hu, 2.0);
      d.half_v = std::max(1.25 * hv, 2.0);
    }
    in.planes.push_back(d);
  };
  for (const Plane& p : planes) add_plane(p, nullptr);
  for (const Section& s : sections) {
    if (planes.empty() && style.plane_opacity > 0) add_plane(s.plane, &s);
    for (const SectionPolygon& sp : s.polygons) {
      auto ring = [&](const Ring2& r) {
        LineDraw l;
        l.closed = true;
        l.width_px = style.section_line_px;
        l.color = palette::outline;
        for (const Point2& q : r) l.points.push_back(s.plane.to_3d(q));
        in.lines.push_back(std::move(l));
      };
      ring(sp.shape.outer);
      for (const Ring2& h : sp.shape.holes) ring(h);
    }
  }
  return in;
}

}  // namespace vtrecon
