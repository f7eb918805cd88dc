#include <vtrecon/biomech/rigid_contact.hpp>

#include <algorithm>

#include <vtrecon/geom/embree_scene.hpp>

namespace vtrecon {

struct RigidContact::Impl {
  std::vector<TriMesh> rest, current;
  TriMesh surface;
  std::vector<int> surface_nodes;
  std::vector<bool> skip;  // per surface vertex
  std::vector<double> rest_gap;  // per surface vertex: its penetration in the rest posture (the contact's zero)
  RigidContactOptions options;
  std::unique_ptr<EmbreeScene> scene;

  void build() {
    std::vector<MeshView> views;
    for (const TriMesh& m : current) views.push_back({m.V.data(), m.num_vertices(), m.F.data(), m.num_faces()});
    scene = std::make_unique<EmbreeScene>(views);
  }
};

RigidContact::RigidContact(std::vector<TriMesh> obstacles, TriMesh surface, std::vector<int> surface_nodes,
                           const MatrixX3d& rest_nodes, const std::vector<int>& skip_nodes,
                           const RigidContactOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->rest = obstacles;
  impl_->current = std::move(obstacles);
  impl_->surface = std::move(surface);
  impl_->surface_nodes = std::move(surface_nodes);
  impl_->options = options;
  std::vector<bool> skip_node;
  for (int n : skip_nodes) {
    if (n >= static_cast<int>(skip_node.size())) skip_node.resize(static_cast<size_t>(n) + 1, false);
    skip_node[static_cast<size_t>(n)] = true;
  }
  for (int n : impl_->surface_nodes) impl_->skip.push_back(n < static_cast<int>(skip_node.size()) && skip_node[static_cast<size_t>(n)]);
  impl_->build();
  impl_->rest_gap.assign(static_cast<size_t>(impl_->surface.num_vertices()), 0.0);
  std::vector<double> gaps = raw_gaps(rest_nodes);
  impl_->rest_gap = std::move(gaps);
}

double RigidContact::max_rest_overlap() const {
  return impl_->rest_gap.empty() ? 0.0 : *std::max_element(impl_->rest_gap.begin(), impl_->rest_gap.end());
}
RigidContact::~RigidContact() = default;
RigidContact::RigidContact(RigidContact&&) noexcept = default;
RigidContact& RigidContact::operator=(RigidContact&&) noexcept = default;

void RigidContact::set_pose(int g, const Eigen::Isometry3d& pose) {
  TriMesh& m = impl_->current[static_cast<size_t>(g)];
  const TriMesh& r = impl_->rest[static_cast<size_t>(g)];
  for (int v = 0; v < m.num_vertices(); ++v) m.V.row(v) = (pose * Eigen::Vector3d(r.V.row(v).transpose())).transpose();
  impl_->scene->refit(g, m.V.data(), m.num_vertices());
  impl_->scene->commit();
}

TriMesh RigidContact::obstacle(int g) const { return impl_->current[static_cast<size_t>(g)]; }

std::vector<double> RigidContact::raw_gaps(const MatrixX3d& x) const {
  std::vector<double> g(static_cast<size_t>(impl_->surface.num_vertices()), 0.0);
  for (const auto& [v, c] : query(x)) g[static_cast<size_t>(v)] = std::max(0.0, c.gap);
  return g;
}

std::vector<Contact> RigidContact::contacts(const MatrixX3d& x) const {
  std::vector<Contact> out;
  for (auto [v, c] : query(x)) {
    c.offset = impl_->rest_gap[static_cast<size_t>(v)];
    c.gap -= c.offset;
    if (c.gap > -impl_->options.margin_mm) out.push_back(c);
  }
  return out;
}

std::vector<std::pair<int, Contact>> RigidContact::query(const MatrixX3d& x) const {
  const Impl& s = *impl_;
  const int nv = s.surface.num_vertices();
  MatrixX3d normals = MatrixX3d::Zero(nv, 3);
  auto pos = [&](int v) { return Eigen::Vector3d(x.row(s.surface_nodes[static_cast<size_t>(v)]).transpose()); };
  for (int f = 0; f < s.surface.num_faces(); ++f) {
    const Eigen::Vector3d a = pos(s.surface.F(f, 0)), b = pos(s.surface.F(f, 1)), c = pos(s.surface.F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);  // area weighted
    for (int k = 0; k < 3; ++k) normals.row(s.surface.F(f, k)) += n.transpose();
  }
  std::vector<Ray> rays;
  std::vector<int> vert;
  for (int v = 0; v < nv; ++v) {
    if (s.skip[static_cast<size_t>(v)] || normals.row(v).norm() == 0) continue;
    // From `margin` outside the tongue, inwards: obstacles just outside p are found too (candidates).
    Ray r;
    r.direction = -normals.row(v).normalized().transpose();
    r.origin = pos(v) - s.options.margin_mm * r.direction;
    r.t_near = 0;
    r.t_far = s.options.margin_mm + s.options.max_depth_mm;
    rays.push_back(r);
    vert.push_back(v);
  }
  std::vector<RayHit> hits(rays.size());
  s.scene->intersect(rays, hits);
  std::vector<std::pair<int, Contact>> out;
  for (size_t i = 0; i < rays.size(); ++i) {
    const RayHit& h = hits[i];
    if (!h.hit()) continue;
    // A back face: the ray started inside the obstacle (p inside, or outside within the margin). A front face
    // before p: p is inside. A front face beyond p lies under the tongue's surface: not this node's contact.
    const bool back = h.normal.dot(rays[i].direction) > 0;
    if (!back && h.t > s.options.margin_mm) continue;
    Contact c;
    c.node = s.surface_nodes[static_cast<size_t>(vert[i])];
    c.normal = h.normal.normalized();
    c.point = h.point;
    c.gap = (h.point - pos(vert[i])).dot(c.normal);
    out.emplace_back(vert[i], c);
  }
  return out;
}

}  // namespace vtrecon
