#include <vtrecon/acoustics/build_radiation_domain.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>

namespace vtrecon::acoustics {
namespace {

constexpr double kPi = std::numbers::pi;
using Vec3 = Eigen::Vector3d;

std::string name_of(const TetMesh& m) { return m.name.empty() ? std::string("(unnamed)") : m.name; }

// The outlet's plane: area-weighted centroid and normal (out of the cavity: boundary triangles are counter-
// clockwise seen from outside), an in-plane basis u, v with u x v = n, the area and the outlet faces.
struct OutletFrame {
  Vec3 c = Vec3::Zero(), n = Vec3::Zero(), u, v;
  double area = 0, a_eq = 0;  // mm^2, mm
  std::vector<int> faces;
};

Vec3 node(const TetMesh& m, int i) { return m.V.row(i).transpose(); }

OutletFrame outlet_frame(const TetMesh& m, double planarity) {
  OutletFrame fr;
  for (int f = 0; f < m.num_boundary_faces(); ++f) {
    if (m.boundary_labels[f] != surface_label::outlet) continue;
    const Vec3 a = node(m, m.B(f, 0)), b = node(m, m.B(f, 1)), c = node(m, m.B(f, 2));
    const Vec3 an = 0.5 * (b - a).cross(c - a);
    fr.n += an;
    fr.area += an.norm();
    fr.c += an.norm() * (a + b + c) / 3.0;
    fr.faces.push_back(f);
  }
  if (fr.faces.empty() || !(fr.area > 0))
    throw InputError("acoustics3d radiation: mesh '" + name_of(m) + "' has no outlet faces of positive area");
  fr.c /= fr.area;
  fr.n.normalize();
  fr.a_eq = std::sqrt(fr.area / kPi);
  fr.u = (std::abs(fr.n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(fr.n).normalized();
  fr.v = fr.n.cross(fr.u);
  double off = 0;
  for (int f : fr.faces)
    for (int k = 0; k < 3; ++k) off = std::max(off, std::abs((node(m, m.B(f, k)) - fr.c).dot(fr.n)));
  if (off > planarity * fr.a_eq)
    throw InputError("acoustics3d radiation: mesh '" + name_of(m) + "': the outlet is not planar (a node lies " +
                     std::to_string(off) + " mm off its fitted plane, equivalent radius " + std::to_string(fr.a_eq) +
                     " mm); expected a flat lip opening (within " + std::to_string(planarity) + " x the radius)");
  return fr;
}

// The outlet's rim as one counter-clockwise loop (about n) of cavity node indices.
std::vector<int> outlet_rim(const TetMesh& m, const OutletFrame& fr) {
  std::map<std::pair<int, int>, int> directed;
  for (int f : fr.faces)
    for (int k = 0; k < 3; ++k) directed[{m.B(f, k), m.B(f, (k + 1) % 3)}]++;
  std::map<int, int> next;
  int edges = 0;
  for (const auto& [e, count] : directed)
    if (!directed.count({e.second, e.first})) {
      if (next.count(e.first)) edges = -1'000'000;  // a node with two outgoing rim edges: not one loop
      next[e.first] = e.second;
      ++edges;
    }
  std::vector<int> loop;
  if (edges > 2) {
    loop.push_back(next.begin()->first);
    while (static_cast<int>(loop.size()) <= edges) {
      auto it = next.find(loop.back());
      if (it == next.end() || it->second == loop.front()) break;
      loop.push_back(it->second);
    }
  }
  if (edges < 3 || static_cast<int>(loop.size()) != edges)
    throw InputError("acoustics3d radiation: mesh '" + name_of(m) +
                     "': the outlet's rim is not a single closed loop; expected one disk-like lip opening");
  return loop;
}

// Baffle-disk nodes: layer-0 position, in-plane polar coordinates about the centre, and whether it is on the
// circle of radius R (shared by every layer).
struct Disk {
  std::vector<int> node;  // layer-0 node index in the output mesh
  std::vector<Vec3> p0;   // mm
  std::vector<double> rho, phi;
  std::vector<double> rim_rho;  // the outlet rim's radius at this node's polar angle (free field's back sweep)
  std::vector<char> on_rim;
  std::vector<std::array<int, 3>> tris;  // disk indices, counter-clockwise about n
  size_t outlet_tris = 0;
};

int add_disk_node(Disk& d, const OutletFrame& fr, const Vec3& p, int index, bool rim) {
  const Vec3 q = p - fr.c;
  d.node.push_back(index);
  d.p0.push_back(p);
  d.rho.push_back(std::hypot(q.dot(fr.u), q.dot(fr.v)));
  d.phi.push_back(std::atan2(q.dot(fr.v), q.dot(fr.u)));
  d.rim_rho.push_back(d.rho.back());
  d.on_rim.push_back(rim ? 1 : 0);
  return static_cast<int>(d.node.size()) - 1;
}

// Polar angles of the rim loop unwrapped from its first node; InputError unless strictly increasing over 2 pi.
std::vector<double> unwrapped_angles(const Disk& d, const std::vector<int>& rim, const std::string& name) {
  std::vector<double> a{d.phi[static_cast<size_t>(rim[0])]};
  for (size_t i = 1; i <= rim.size(); ++i) {
    double step = d.phi[static_cast<size_t>(rim[i % rim.size()])] - d.phi[static_cast<size_t>(rim[i - 1])];
    step = std::remainder(step, 2 * kPi);
    if (!(step > 0))
      throw InputError("acoustics3d radiation: mesh '" + name +
                       "': the outlet's rim is not star-shaped about its centroid; expected a lip opening every "
                       "ray from its centre crosses once");
    a.push_back(a.back() + step);
  }
  if (std::abs(a.back() - a.front() - 2 * kPi) > 1e-6)
    throw InputError("acoustics3d radiation: mesh '" + name + "': the outlet's rim winds " +
                     std::to_string((a.back() - a.front()) / (2 * kPi)) + " times about its centroid; expected once");
  return a;
}

// Rim radius at angle phi (unwrapped angles `ang`, size rim + 1), piecewise linear.
double rim_radius(const Disk& d, const std::vector<int>& rim, const std::vector<double>& ang, double phi) {
  while (phi < ang.front()) phi += 2 * kPi;
  while (phi >= ang.back()) phi -= 2 * kPi;
  const size_t i = static_cast<size_t>(std::upper_bound(ang.begin(), ang.end(), phi) - ang.begin()) - 1;
  const double w = (phi - ang[i]) / (ang[i + 1] - ang[i]);
  return (1 - w) * d.rho[static_cast<size_t>(rim[i])] + w * d.rho[static_cast<size_t>(rim[(i + 1) % rim.size()])];
}

// Triangles between an inner and an outer ring (disk indices, counter-clockwise, both starting at the same
// angle), zipped by normalised angle.
void zip_rings(Disk& d, const std::vector<int>& in, const std::vector<double>& a_in, const std::vector<int>& out,
               const std::vector<double>& a_out) {
  const size_t n1 = in.size(), n2 = out.size();
  size_t i = 0, j = 0;
  while (i < n1 || j < n2) {
    const double next_in = i < n1 ? a_in[i + 1] : 1e9, next_out = j < n2 ? a_out[j + 1] : 1e9;
    if (j < n2 && next_out <= next_in + 1e-12) {
      d.tris.push_back({in[i % n1], out[j % n2], out[(j + 1) % n2]});
      ++j;
    } else {
      d.tris.push_back({in[i % n1], out[j % n2], in[(i + 1) % n1]});
      ++i;
    }
  }
}

// Positions 0 = x_0 < ... < x_n = 1 of a graded spacing over `span`: steps grow by `growth` from `first` until
// they reach `cap` (all lengths in one unit), then stay there; the whole is scaled to end at exactly 1.
std::vector<double> graded(double span, double first, double growth, double cap) {
  first = std::min(first, cap);
  std::vector<double> x{0.0};
  double step = first;
  while (x.back() + 0.5 * step < span) {
    x.push_back(x.back() + step);
    step = std::min(cap, step * growth);
  }
  if (x.size() < 2) x.push_back(span);
  for (double& v : x) v /= x.back();
  return x;
}

// The baffle disk: outlet triangles, then rings out to radius R (mm). New nodes are numbered from `next`.
Disk baffle_disk(const TetMesh& m, const OutletFrame& fr, const RadiationDomainOptions& o, double R, int& rings) {
  Disk d;
  std::map<int, int> of_node;
  for (int f : fr.faces) {
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k) {
      const int v = m.B(f, k);
      if (!of_node.count(v)) of_node[v] = add_disk_node(d, fr, node(m, v), v, false);
      t[static_cast<size_t>(k)] = of_node[v];
    }
    d.tris.push_back(t);
  }
  d.outlet_tris = d.tris.size();
  std::vector<int> ring;
  for (int v : outlet_rim(m, fr)) ring.push_back(of_node[v]);
  const std::vector<double> ang = unwrapped_angles(d, ring, name_of(m));
  double edge = 0, rho_mean = 0;
  for (size_t i = 0; i < ring.size(); ++i) {
    edge += (d.p0[static_cast<size_t>(ring[i])] - d.p0[static_cast<size_t>(ring[(i + 1) % ring.size()])]).norm();
    rho_mean += d.rho[static_cast<size_t>(ring[i])];
  }
  edge /= static_cast<double>(ring.size());
  rho_mean /= static_cast<double>(ring.size());
  const double cap = o.max_spacing * 1e3;  // mm
  // The equal-angle sweep stretches radial disk spacing by up to pi/2 on the hemisphere: cap the rings at 2/pi.
  const std::vector<double> tau = graded(R - rho_mean, edge, o.ring_growth, cap * 2 / kPi);
  rings = static_cast<int>(tau.size()) - 1;
  const int needed = std::max(o.min_ring_nodes, static_cast<int>(std::ceil(2 * kPi * R / cap)));
  const int nodes = std::max(static_cast<int>(ring.size()), needed);
  std::vector<double> a_in(ang.size());
  for (size_t i = 0; i < ang.size(); ++i) a_in[i] = (ang[i] - ang[0]) / (2 * kPi);
  // A rim with enough nodes keeps its own polar angles on every ring: each ring node then moves outwards along its
  // rim node's ray, so consecutive rings are nested sector by sector and no zipped triangle can fold, however
  // elongated the lip opening (uniform angles against a wide, flat rim folded triangles beside its flat sides).
  const bool rim_angles = static_cast<int>(ring.size()) >= needed;
  int next = m.num_nodes();
  for (int j = 1; j <= rings; ++j) {
    std::vector<int> out;
    std::vector<double> a_out;
    for (int k = 0; k <= nodes; ++k) {
      a_out.push_back(rim_angles ? a_in[static_cast<size_t>(k)] : static_cast<double>(k) / nodes);
      if (k == nodes) break;
      const double phi = rim_angles ? ang[static_cast<size_t>(k)] : ang[0] + 2 * kPi * k / nodes;
      const double rb = rim_radius(d, ring, ang, phi), r = j == rings ? R : rb + (R - rb) * tau[static_cast<size_t>(j)];
      out.push_back(add_disk_node(d, fr, fr.c + r * (std::cos(phi) * fr.u + std::sin(phi) * fr.v), next++,
                                  j == rings));
      d.rim_rho.back() = rb;
    }
    zip_rings(d, ring, a_in, out, a_out);
    ring = out;
    a_in = a_out;
  }
  return d;
}

// The equal-angle map of a disk point onto the hemisphere of radius R (mm).
Vec3 on_hemisphere(const Disk& d, const OutletFrame& fr, size_t i, double R) {
  const double theta = 0.5 * kPi * std::min(1.0, d.rho[i] / R);
  return fr.c + R * (std::sin(theta) * (std::cos(d.phi[i]) * fr.u + std::sin(d.phi[i]) * fr.v) +
                     std::cos(theta) * fr.n);
}

// Node index of disk node i on layer l (layer 0: the disk's own; rim nodes are shared by every layer).
struct LayerIndex {
  std::vector<std::vector<int>> index;  // [layer][disk node]
  int operator()(int l, int i) const { return index[static_cast<size_t>(l)][static_cast<size_t>(i)]; }
};

LayerIndex sweep_nodes(const Disk& d, const OutletFrame& fr, double R, const std::vector<double>& t_of,
                       std::vector<Vec3>& new_nodes, int first_new) {
  const int layers = static_cast<int>(t_of.size()) - 1;
  LayerIndex li;
  li.index.assign(static_cast<size_t>(layers) + 1, d.node);
  for (size_t i = 0; i < d.node.size(); ++i)
    if (d.node[i] >= first_new) new_nodes.push_back(d.p0[i]);
  for (int l = 1; l <= layers; ++l) {
    const double t = t_of[static_cast<size_t>(l)];
    for (size_t i = 0; i < d.node.size(); ++i) {
      if (d.on_rim[i]) continue;
      li.index[static_cast<size_t>(l)][i] = first_new + static_cast<int>(new_nodes.size());
      new_nodes.push_back((1 - t) * d.p0[i] + t * on_hemisphere(d, fr, i, R));
    }
  }
  return li;
}

// Free field: the baffle annulus swept backwards (against n) onto the back of the sphere, around the outside of
// a thin-walled pipe continuing the outlet rim straight back along -n. A node at polar (rho, phi) with rim radius
// rb(phi) goes to the sphere point at angle theta from -n, theta = theta0 + s (pi/2 - theta0), s = (rho - rb) /
// (R - rb), theta0 = asin(rb / R) (where the pipe leaves the sphere): the rim runs straight back along the pipe
// wall, the circle of radius R stays put. Rim nodes of layer 0 are the cavity's (the lip edge is shared); every
// later layer's are new nodes, so the pipe's outside is a wall of its own, not joined to the cavity's inside.
LayerIndex back_sweep_nodes(const Disk& d, const OutletFrame& fr, double R, const std::vector<double>& t_of,
                            std::vector<Vec3>& new_nodes, int first_new) {
  const int layers = static_cast<int>(t_of.size()) - 1;
  std::vector<char> annulus(d.node.size(), 0);
  for (size_t k = d.outlet_tris; k < d.tris.size(); ++k)
    for (int v : d.tris[k]) annulus[static_cast<size_t>(v)] = 1;
  LayerIndex li;
  li.index.assign(static_cast<size_t>(layers) + 1, d.node);
  for (int l = 1; l <= layers; ++l) {
    const double t = t_of[static_cast<size_t>(l)];
    for (size_t i = 0; i < d.node.size(); ++i) {
      if (d.on_rim[i] || !annulus[i]) continue;
      const double rb = std::min(d.rim_rho[i], d.rho[i]);
      const double sfrac = std::clamp((d.rho[i] - rb) / std::max(R - rb, 1e-12), 0.0, 1.0);
      const double th0 = std::asin(std::min(1.0, rb / R)), th = th0 + sfrac * (0.5 * kPi - th0);
      const Vec3 target = fr.c + R * (std::sin(th) * (std::cos(d.phi[i]) * fr.u + std::sin(d.phi[i]) * fr.v) -
                                      std::cos(th) * fr.n);
      li.index[static_cast<size_t>(l)][i] = first_new + static_cast<int>(new_nodes.size());
      new_nodes.push_back((1 - t) * d.p0[i] + t * target);
    }
  }
  return li;
}

double signed_volume(const std::vector<Vec3>& x, const std::array<int, 4>& t) {
  return (x[static_cast<size_t>(t[1])] - x[static_cast<size_t>(t[0])])
             .cross(x[static_cast<size_t>(t[2])] - x[static_cast<size_t>(t[0])])
             .dot(x[static_cast<size_t>(t[3])] - x[static_cast<size_t>(t[0])]) /
         6.0;
}

// Prisms of every disk triangle and layer cut into 3 tetrahedra (sorted disk indices s0 < s1 < s2):
// {lo s0, lo s1, lo s2, hi s0}, {lo s1, lo s2, hi s0, hi s1}, {lo s2, hi s0, hi s1, hi s2}; tetrahedron k is flat
// when s_k is on the rim circle and dropped. Orientation follows the parity of the sort.
// `first_tri`: sweep d.tris from there on (the free field's back sweep takes the annulus only); `flip`: the sweep
// runs against n (the back), which mirrors every prism.
std::vector<std::array<int, 4>> sweep_tets(const Disk& d, const LayerIndex& li, int layers,
                                           const std::vector<Vec3>& x, const std::string& name,
                                           size_t first_tri = 0, bool flip = false) {
  std::vector<std::array<int, 4>> tets;
  int inverted = 0;
  for (size_t ti = first_tri; ti < d.tris.size(); ++ti) {
    const auto& t = d.tris[ti];
    std::array<int, 3> s = t;
    std::sort(s.begin(), s.end());
    const bool even = (s[0] == t[0] && s[1] == t[1]) || (s[0] == t[1] && s[1] == t[2]) ||
                      (s[0] == t[2] && s[1] == t[0]);
    for (int l = 0; l < layers; ++l) {
      auto lo = [&](int k) { return li(l, s[static_cast<size_t>(k)]); };
      auto hi = [&](int k) { return li(l + 1, s[static_cast<size_t>(k)]); };
      const std::array<std::array<int, 4>, 3> cut{{{lo(0), lo(1), lo(2), hi(0)},
                                                   {lo(1), lo(2), hi(0), hi(1)},
                                                   {lo(2), hi(0), hi(1), hi(2)}}};
      for (int k = 0; k < 3; ++k) {
        if (d.on_rim[static_cast<size_t>(s[static_cast<size_t>(k)])]) continue;
        std::array<int, 4> tet = cut[static_cast<size_t>(k)];
        if (!even != flip) std::swap(tet[2], tet[3]);
        if (!(signed_volume(x, tet) > 0)) ++inverted;
        tets.push_back(tet);
      }
    }
  }
  if (inverted > 0)
    throw RunError("acoustics3d radiation: mesh '" + name + "': sweeping the baffle disk onto the hemisphere gave " +
                   std::to_string(inverted) + " inverted tetrahedra; try a larger --radius or another growth");
  return tets;
}

void check_options(const RadiationDomainOptions& o) {
  if (!(o.radius >= 0) || !(o.radius_factor > 1) || !(o.ring_growth >= 1.01) || !(o.layer_growth >= 1.01) ||
      o.min_ring_nodes < 6 || !(o.planarity_tolerance > 0) || !(o.max_spacing > 0))
    throw InputError("acoustics3d radiation: options radius " + std::to_string(o.radius) + " m, radius factor " +
                     std::to_string(o.radius_factor) + ", growth " + std::to_string(o.ring_growth) + "/" +
                     std::to_string(o.layer_growth) + ", ring nodes " + std::to_string(o.min_ring_nodes) +
                     ", max spacing " + std::to_string(o.max_spacing) +
                     " m; expected radius >= 0, factor > 1, growths >= 1.01, ring nodes >= 6, tolerance and spacing > 0");
}

double mean_outlet_edge(const TetMesh& m, const OutletFrame& fr) {
  double sum = 0;
  for (int f : fr.faces)
    for (int k = 0; k < 3; ++k) sum += (node(m, m.B(f, k)) - node(m, m.B(f, (k + 1) % 3))).norm();
  return sum / (3.0 * static_cast<double>(fr.faces.size()));
}

// The sphere's faces of the free field's back sweep (the annulus' top layer), oriented away from the centre.
void back_far_faces(const Disk& d, const LayerIndex& back, const std::vector<Vec3>& x, const Vec3& c,
                    std::vector<std::array<int, 3>>& faces, std::vector<int>& labels) {
  const int top = static_cast<int>(back.index.size()) - 1;
  for (size_t k = d.outlet_tris; k < d.tris.size(); ++k) {
    std::array<int, 3> f{back(top, d.tris[k][0]), back(top, d.tris[k][1]), back(top, d.tris[k][2])};
    const Vec3 a = x[static_cast<size_t>(f[0])], b = x[static_cast<size_t>(f[1])], e = x[static_cast<size_t>(f[2])];
    if ((b - a).cross(e - a).dot((a + b + e) / 3.0 - c) < 0) std::swap(f[1], f[2]);
    faces.push_back(f);
    labels.push_back(radiation_far_label);
  }
}

void append_mesh(RadiationDomain& r, const TetMesh& cavity, const Disk& d, const LayerIndex& li,
                 const std::vector<Vec3>& x, const std::vector<std::array<int, 4>>& tets,
                 const LayerIndex* back = nullptr) {
  TetMesh& m = r.mesh;
  const int n0 = cavity.num_nodes(), t0 = cavity.num_tets(), f0 = cavity.num_boundary_faces();
  m.name = cavity.name;
  m.V.resize(static_cast<Eigen::Index>(x.size()), 3);
  for (size_t i = 0; i < x.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = x[i].transpose();
  m.T.resize(t0 + static_cast<Eigen::Index>(tets.size()), 4);
  m.T.topRows(t0) = cavity.T;
  for (size_t i = 0; i < tets.size(); ++i)
    for (int k = 0; k < 4; ++k) m.T(t0 + static_cast<Eigen::Index>(i), k) = tets[i][static_cast<size_t>(k)];
  m.subdomains = Eigen::VectorXi::Ones(m.T.rows());
  if (cavity.subdomains.size() == t0) m.subdomains.head(t0) = cavity.subdomains;
  m.subdomains.tail(static_cast<Eigen::Index>(tets.size())).setConstant(m.subdomains.head(t0).maxCoeff() + 1);
  std::vector<std::array<int, 3>> faces;
  std::vector<int> labels;
  const int top = static_cast<int>(li.index.size()) - 1;
  for (size_t k = 0; k < d.tris.size(); ++k) {
    const auto& t = d.tris[k];
    if (k >= d.outlet_tris && !back) {  // baffle annulus, normal -n (out of the half-ball)
      faces.push_back({li(0, t[0]), li(0, t[2]), li(0, t[1])});
      labels.push_back(radiation_baffle_label);
    }
    faces.push_back({li(top, t[0]), li(top, t[1]), li(top, t[2])});
    labels.push_back(radiation_far_label);
  }
  if (back) back_far_faces(d, *back, x, r.centre, faces, labels);
  m.B.resize(f0 + static_cast<Eigen::Index>(faces.size()), 3);
  m.boundary_labels.resize(m.B.rows());
  m.B.topRows(f0) = cavity.B;
  m.boundary_labels.head(f0) = cavity.boundary_labels;
  for (size_t i = 0; i < faces.size(); ++i) {
    for (int k = 0; k < 3; ++k) m.B(f0 + static_cast<Eigen::Index>(i), k) = faces[i][static_cast<size_t>(k)];
    m.boundary_labels[f0 + static_cast<Eigen::Index>(i)] = labels[i];
  }
  r.cavity_tets = t0;
  r.radiation_tets = static_cast<int>(tets.size());
  r.baffle_faces = back ? 0 : static_cast<int>(d.tris.size() - d.outlet_tris);
  r.far_faces = static_cast<int>(d.tris.size() + (back ? d.tris.size() - d.outlet_tris : 0));
  (void)n0;
}

}  // namespace

RadiationDomain build_radiation_domain(const TetMesh& cavity, const RadiationDomainOptions& o) {
  check_options(o);
  const OutletFrame fr = outlet_frame(cavity, o.planarity_tolerance);
  RadiationDomain r;
  const double R = o.radius > 0 ? o.radius * 1e3 : o.radius_factor * fr.a_eq;  // mm
  double rho_max = 0;
  for (int f : fr.faces)
    for (int k = 0; k < 3; ++k) {
      const Vec3 q = node(cavity, cavity.B(f, k)) - fr.c;
      rho_max = std::max(rho_max, (q - q.dot(fr.n) * fr.n).norm());
    }
  if (!(R > 1.5 * rho_max))
    throw InputError("acoustics3d radiation: mesh '" + name_of(cavity) + "': radius " + std::to_string(R) +
                     " mm; expected more than 1.5 x the outlet's largest radius (" + std::to_string(rho_max) + " mm)");
  const Disk d = baffle_disk(cavity, fr, o, R, r.rings);
  const double h0 = mean_outlet_edge(cavity, fr);
  const std::vector<double> t_of = graded(R, h0, o.layer_growth, o.max_spacing * 1e3);
  r.layers = static_cast<int>(t_of.size()) - 1;
  std::vector<Vec3> x;
  for (int i = 0; i < cavity.num_nodes(); ++i) x.push_back(node(cavity, i));
  std::vector<Vec3> added;
  const LayerIndex li = sweep_nodes(d, fr, R, t_of, added, cavity.num_nodes());
  x.insert(x.end(), added.begin(), added.end());
  auto tets = sweep_tets(d, li, r.layers, x, name_of(cavity));
  r.centre = fr.c;
  if (o.baffle) {
    append_mesh(r, cavity, d, li, x, tets);
  } else {  // free field: the back half around the pipe's outside, joined to the front through the annulus
    std::vector<Vec3> back_added;
    const LayerIndex back =
        back_sweep_nodes(d, fr, R, t_of, back_added, static_cast<int>(x.size()));
    x.insert(x.end(), back_added.begin(), back_added.end());
    const auto back_tets = sweep_tets(d, back, r.layers, x, name_of(cavity), d.outlet_tris, true);
    tets.insert(tets.end(), back_tets.begin(), back_tets.end());
    append_mesh(r, cavity, d, li, x, tets, &back);
  }
  r.baffle = o.baffle;
  r.normal = fr.n;
  r.radius = R * 1e-3;
  r.outlet_radius = fr.a_eq * 1e-3;
  return r;
}

AcousticMesh make_radiation_acoustic_mesh(const TetMesh& cavity, const RadiationDomainOptions& radiation,
                                          const AcousticMeshOptions& mesh_options, RadiationDomain* info) {
  RadiationDomain r = build_radiation_domain(cavity, radiation);
  AcousticMesh am = make_acoustic_mesh(r.mesh, mesh_options);
  am.radiation_first_element = r.cavity_tets;
  am.far_radius = r.radius;
  if (am.order == 2) {  // isoparametric hemisphere: mid-edge nodes onto the sphere
    const Vec3 c = r.centre * 1e-3;
    for (int f = 0; f < am.num_faces(); ++f)
      if (am.face_group[static_cast<size_t>(f)] == BoundaryGroup::far_field)
        for (int e = 3; e < 6; ++e) {
          const Vec3 p = am.nodes.row(am.faces(f, e)).transpose();
          am.nodes.row(am.faces(f, e)) = (c + r.radius * (p - c).normalized()).transpose();
        }
  }
  if (info) *info = std::move(r);
  return am;
}

}  // namespace vtrecon::acoustics
