#include "mesh_queries.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <functional>
#include <map>
#include <numeric>

namespace vtrecon::test {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SM = CGAL::Surface_mesh<K::Point_3>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<SM>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

struct MeshQuery::Impl {
  SM sm;
  std::unique_ptr<Tree> tree;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<SM, K>> side;
};

MeshQuery::MeshQuery(const TriMesh& m) : impl_(std::make_unique<Impl>()) {
  std::vector<SM::Vertex_index> vs;
  for (int i = 0; i < m.V.rows(); ++i) vs.push_back(impl_->sm.add_vertex(K::Point_3(m.V(i, 0), m.V(i, 1), m.V(i, 2))));
  for (int f = 0; f < m.F.rows(); ++f) impl_->sm.add_face(vs[m.F(f, 0)], vs[m.F(f, 1)], vs[m.F(f, 2)]);
  impl_->tree = std::make_unique<Tree>(faces(impl_->sm).first, faces(impl_->sm).second, impl_->sm);
  impl_->tree->accelerate_distance_queries();
  impl_->side = std::make_unique<CGAL::Side_of_triangle_mesh<SM, K>>(*impl_->tree);
  bbox_min = m.V.colwise().minCoeff().transpose();
  bbox_max = m.V.colwise().maxCoeff().transpose();
}
MeshQuery::~MeshQuery() = default;
MeshQuery::MeshQuery(MeshQuery&&) noexcept = default;

bool MeshQuery::inside(const Eigen::Vector3d& p) const {
  if ((p.array() < bbox_min.array()).any() || (p.array() > bbox_max.array()).any()) return false;
  return (*impl_->side)(K::Point_3(p.x(), p.y(), p.z())) != CGAL::ON_UNBOUNDED_SIDE;
}

double MeshQuery::distance(const Eigen::Vector3d& p) const {
  return std::sqrt(CGAL::to_double(impl_->tree->squared_distance(K::Point_3(p.x(), p.y(), p.z()))));
}

PlaneCut cut_mesh(const TriMesh& m, const Eigen::Vector3d& o, const Eigen::Vector3d& n, double radius) {
  std::vector<double> d(m.V.rows());
  for (int i = 0; i < m.V.rows(); ++i) d[i] = n.dot(m.V.row(i).transpose() - o);
  auto pos = [&](int i) { return d[i] >= 0; };  // a vertex on the plane counts as above (consistent, no holes)
  PlaneCut cut;
  std::map<std::pair<int, int>, int> edge_node;
  std::vector<int> parent;
  auto node = [&](int a, int b) {
    auto key = std::minmax(a, b);
    auto it = edge_node.find(key);
    if (it != edge_node.end()) return it->second;
    const int id = static_cast<int>(parent.size());
    parent.push_back(id);
    edge_node.emplace(key, id);
    return id;
  };
  std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
  for (int f = 0; f < m.F.rows(); ++f) {
    const int v[3] = {m.F(f, 0), m.F(f, 1), m.F(f, 2)};
    std::vector<Eigen::Vector3d> pts;
    std::vector<std::pair<int, int>> crossed;
    for (int e = 0; e < 3; ++e) {
      const int a = v[e], b = v[(e + 1) % 3];
      if (pos(a) == pos(b)) continue;
      const double t = d[a] / (d[a] - d[b]);
      const Eigen::Vector3d pa = m.V.row(a).transpose(), pb = m.V.row(b).transpose();
      pts.push_back(pa + t * (pb - pa));
      crossed.emplace_back(a, b);
    }
    if (pts.size() != 2) continue;
    if ((pts[0] - o).norm() > radius && (pts[1] - o).norm() > radius) continue;
    const Eigen::Vector3d p0 = m.V.row(v[0]).transpose(), p1 = m.V.row(v[1]).transpose(), p2 = m.V.row(v[2]).transpose();
    const Eigen::Vector3d nf = (p1 - p0).cross(p2 - p0);
    Eigen::Vector3d a = pts[0], b = pts[1];
    if ((b - a).cross(n).dot(nf) < 0) std::swap(a, b);  // outward normal of the section = (b - a) x n
    cut.area += 0.5 * (a - o).cross(b - o).dot(n);
    const int n0 = node(crossed[0].first, crossed[0].second), n1 = node(crossed[1].first, crossed[1].second);
    parent[find(n0)] = find(n1);
  }
  std::vector<int> roots;
  for (int i = 0; i < static_cast<int>(parent.size()); ++i) roots.push_back(find(i));
  std::sort(roots.begin(), roots.end());
  cut.loops = static_cast<int>(std::unique(roots.begin(), roots.end()) - roots.begin());
  return cut;
}

}  // namespace vtrecon::test
