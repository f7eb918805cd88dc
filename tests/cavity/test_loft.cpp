// Lofting from sections to certified, labelled surfaces: tube and branching lofts on analytic sections whose
// exact volumes are known, remeshing, certification and surface comparison.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <set>

#include <vtrecon/cavity/certify_surface.hpp>
#include <vtrecon/cavity/compare_surfaces.hpp>
#include <vtrecon/cavity/loft_branching.hpp>
#include <vtrecon/cavity/loft_tube.hpp>
#include <vtrecon/cavity/remesh_surface.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>

namespace vtrecon {
namespace {

constexpr double kPi = std::numbers::pi;

Ring2 circle(double cx, double cy, double r, int n, double ry = -1) {
  if (ry < 0) ry = r;
  Ring2 ring;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * kPi * k / n;
    ring.emplace_back(cx + r * std::cos(t), cy + ry * std::sin(t));
  }
  return ring;
}

SectionPolygon poly(Ring2 outer, std::vector<Ring2> holes = {}, int label = 0) {
  SectionPolygon p;
  p.shape.outer = std::move(outer);
  p.shape.outer_labels.assign(p.shape.outer.size(), label);
  for (Ring2& h : holes) {
    std::reverse(h.begin(), h.end());  // holes clockwise
    p.shape.hole_labels.emplace_back(h.size(), label);
    p.shape.holes.push_back(std::move(h));
  }
  return p;
}

Section section_at(double z, std::vector<SectionPolygon> polys) {
  Section s;
  s.plane = Plane::from_normal({0, 0, z}, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  s.s = z;
  s.polygons = std::move(polys);
  update_measures(s);
  return s;
}

TubeLoftOptions tube_opts(int samples, bool certify = true) {
  TubeLoftOptions o;
  o.samples = samples;
  o.certify = certify;
  return o;
}

RemeshOptions remesh_opts(double target) {
  RemeshOptions o;
  o.target_edge_mm = target;
  return o;
}

double volume(const TriMesh& m) {
  double v = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

int count_label(const TriMesh& m, int label) {
  int n = 0;
  for (int f = 0; f < m.num_faces(); ++f) n += m.labels[f] == label;
  return n;
}

void expect_certified(const TriMesh& m) {
  const Certification c = check_surface(m);
  EXPECT_TRUE(c.certified()) << to_json(c).dump();
  EXPECT_TRUE(c.check.closed);
  EXPECT_TRUE(c.check.manifold);
  EXPECT_TRUE(c.check.outward);
  EXPECT_EQ(c.check.self_intersections, 0);
  EXPECT_EQ(c.check.degenerate_faces, 0);
}

std::vector<Section> cylinder_sections(double r, double length, int planes, int n = 256) {
  std::vector<Section> s;
  for (int i = 0; i < planes; ++i) s.push_back(section_at(length * i / (planes - 1), {poly(circle(0, 0, r, n))}));
  return s;
}

TEST(LoftTube, TwoCirclesGiveACylinderOfExactVolume) {
  const std::vector<Section> s = cylinder_sections(10.0, 50.0, 2);
  const TubeLoftResult r = loft_tube(s, tube_opts(128));
  expect_certified(r.mesh);
  const double exact = kPi * 100.0 * 50.0;
  EXPECT_NEAR(volume(r.mesh), exact, 0.005 * exact);
  EXPECT_NEAR(r.check.volume, exact, 0.005 * exact);
  EXPECT_EQ(r.mesh.num_vertices(), 2 * 128);
  EXPECT_EQ(count_label(r.mesh, surface_label::inlet), 126);  // N - 2 cap triangles, no new vertex
  EXPECT_EQ(count_label(r.mesh, surface_label::outlet), 126);
  EXPECT_EQ(count_label(r.mesh, surface_label::wall(0)), 2 * 128);
  EXPECT_TRUE(r.diagnostics.fixed_caps);
  EXPECT_LT(r.diagnostics.max_twist_deg, 1.0);
  // The inlet faces the glottis side (-z), the outlet the lips (+z).
  for (int f = 0; f < r.mesh.num_faces(); ++f) {
    if (r.mesh.labels[f] != surface_label::inlet && r.mesh.labels[f] != surface_label::outlet) continue;
    const Eigen::Vector3d a = r.mesh.V.row(r.mesh.F(f, 0)), b = r.mesh.V.row(r.mesh.F(f, 1)),
                          c = r.mesh.V.row(r.mesh.F(f, 2));
    const double nz = (b - a).cross(c - a).z();
    EXPECT_EQ(nz > 0, r.mesh.labels[f] == surface_label::outlet);
  }
}

TEST(LoftTube, EdgeLabelsBecomeWallAndBridgeLabels) {
  std::vector<Section> s = cylinder_sections(10.0, 20.0, 3, 64);
  for (Section& sec : s)
    for (int k = 0; k < 64; ++k) sec.polygons[0].shape.outer_labels[k] = k < 32 ? 3 : kBridgeEdge;
  const TubeLoftResult r = loft_tube(s, tube_opts(64));
  expect_certified(r.mesh);
  const int wall3 = count_label(r.mesh, surface_label::wall(3)), bridge = count_label(r.mesh, surface_label::bridge);
  EXPECT_EQ(wall3 + bridge, 2 * 2 * 64);
  EXPECT_NEAR(wall3, bridge, 8);
  // Upper half (y > 0) came from articulator 3, lower half is the bridge.
  for (int f = 0; f < r.mesh.num_faces(); ++f) {
    const int l = r.mesh.labels[f];
    if (l != surface_label::wall(3) && l != surface_label::bridge) continue;
    const double y = (r.mesh.V(r.mesh.F(f, 0), 1) + r.mesh.V(r.mesh.F(f, 1), 1) + r.mesh.V(r.mesh.F(f, 2), 1)) / 3;
    if (std::abs(y) > 1.5) {
      EXPECT_EQ(l == surface_label::wall(3), y > 0) << "face " << f << " y " << y;
    }
  }
}

TEST(LoftTube, StartPlanePutsVertexZeroOnTheMidSagittalPlane) {
  std::vector<Section> s;
  for (int i = 0; i < 6; ++i) {
    Ring2 r = circle(0.3 * i, 0.5, 6 + i, 200, 4);
    std::rotate(r.begin(), r.begin() + 37 * i, r.end());  // input start points anywhere
    s.push_back(section_at(3.0 * i, {poly(r)}));
  }
  TubeLoftOptions o;
  o.samples = 48;
  o.start_plane = Plane::from_normal(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX());
  o.start_side = Eigen::Vector3d::UnitX();
  const TubeLoftResult r = loft_tube(s, o);
  expect_certified(r.mesh);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(r.mesh.V(i * 48, 1), 0.0, 1e-9) << "section " << i;
    EXPECT_GT(r.mesh.V(i * 48, 0), 0.3 * i) << "section " << i;  // the +x crossing, on every section
  }
}

TEST(LoftTube, StartLinePutsVertexZeroNearestToTheLine) {
  std::vector<Section> s = cylinder_sections(6.0, 20.0, 5, 180);
  TubeLoftOptions o;
  o.samples = 40;
  o.start_line = std::make_pair(Eigen::Vector3d(0.5, 6.2, 0), Eigen::Vector3d(-0.05, 0, 1));  // slanted
  const TubeLoftResult r = loft_tube(s, o);
  for (int i = 0; i < 5; ++i) {
    // The line pierces plane z at (0.5 - 0.05 z, 6.2): vertex 0 is the contour point nearest to it.
    const Eigen::Vector2d q(0.5 - 0.05 * 5.0 * i, 6.2), v0(r.mesh.V(i * 40, 0), r.mesh.V(i * 40, 1));
    const Ring2& ring = s[i].polygons[0].shape.outer;
    double nearest = 1e9;
    for (size_t k = 0; k < ring.size(); ++k) {
      const Eigen::Vector2d a = ring[k], d = ring[(k + 1) % ring.size()] - a;
      const double f = std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      nearest = std::min(nearest, (a + f * d - q).norm());
    }
    EXPECT_NEAR((v0 - q).norm(), nearest, 1e-9) << "section " << i;
    EXPECT_NEAR(v0.x(), 0.5 - 0.25 * i, 0.1) << "section " << i;
  }
}

TEST(LoftTube, DeformingSequenceKeepsIdenticalConnectivity) {
  TubeLoftOptions o;
  o.samples = 64;
  o.start_plane = Plane::from_normal(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX());
  MatrixX3i F0;
  Eigen::VectorXi L0;
  for (int frame = 0; frame < 30; ++frame) {
    std::vector<Section> s;
    for (int i = 0; i < 25; ++i) {
      const double z = 2.0 * i;
      const double rx = 8 + 2 * std::sin(z / 10 + frame / 5.0), ry = 5 + 1.5 * std::cos(z / 7 - frame / 4.0);
      const double cx = 2 * std::sin(frame / 7.0) * z / 48;
      // Vertex counts vary between sections and frames like real boundaries do.
      s.push_back(section_at(z, {poly(circle(cx, 0.2 * std::sin(z + frame), rx, 90 + (i * 7 + frame) % 40, ry))}));
    }
    const TubeLoftResult r = loft_tube(s, o);  // certifies, throws otherwise
    ASSERT_TRUE(r.check.certified()) << "frame " << frame;
    ASSERT_TRUE(r.diagnostics.fixed_caps);
    if (frame == 0) {
      F0 = r.mesh.F;
      L0 = r.mesh.labels;
    } else {
      ASSERT_EQ(r.mesh.F, F0) << "frame " << frame;
      ASSERT_EQ(r.mesh.labels, L0) << "frame " << frame;
    }
  }
}

TEST(LoftTube, RejectsBadInput) {
  const std::vector<Section> one = cylinder_sections(5, 10, 2);
  EXPECT_THROW(loft_tube(std::span(one).first(1)), InputError);
  std::vector<Section> s = cylinder_sections(5, 10, 3);
  s[1].polygons[0].shape.outer.resize(2);
  s[1].polygons[0].shape.outer_labels.resize(2);
  EXPECT_THROW(loft_tube(s), InputError);
  s = cylinder_sections(5, 10, 3);
  s[2].polygons[0].shape.outer_labels.pop_back();
  EXPECT_THROW(loft_tube(s), InputError);
  s = cylinder_sections(5, 10, 3);
  s[1].polygons[0].shape.outer[3].x() = std::nan("");
  EXPECT_THROW(loft_tube(s), InputError);
  s = cylinder_sections(5, 10, 3);
  std::swap(s[0], s[1]);  // not ordered along the normals
  EXPECT_THROW(loft_tube(s), InputError);
  s = cylinder_sections(5, 10, 3);
  EXPECT_THROW(loft_tube(s, tube_opts(4)), InputError);
}

TEST(LoftBranching, TwoCirclesGiveACylinderOfExactVolume) {
  const std::vector<Section> s = cylinder_sections(10.0, 50.0, 2);
  const BranchingLoftResult r = loft_branching(s);
  expect_certified(r.mesh);
  const double exact = kPi * 100.0 * 50.0;
  EXPECT_NEAR(volume(r.mesh), exact, 0.005 * exact);
  EXPECT_EQ(r.diagnostics.correspondences, 1);
  EXPECT_GT(count_label(r.mesh, surface_label::inlet), 0);
  EXPECT_GT(count_label(r.mesh, surface_label::outlet), 0);
}

// One tube from z = 0 to z = 4, two from z = 6 to z = 10.
std::vector<Section> y_sections() {
  std::vector<Section> s;
  for (int i = 0; i <= 5; ++i) {
    const double z = 2.0 * i;
    if (z <= 4)
      s.push_back(section_at(z, {poly(circle(0, 0, 6, 160))}));
    else
      s.push_back(section_at(z, {poly(circle(-3.5, 0, 3, 100)), poly(circle(3.5, 0, 3, 100))}));
  }
  return s;
}

TEST(LoftBranching, CircleSplittingIntoTwo) {
  const BranchingLoftResult r = loft_branching(y_sections());
  expect_certified(r.mesh);
  EXPECT_EQ(r.diagnostics.splits, 1);
  EXPECT_EQ(r.diagnostics.merges, 0);
  EXPECT_EQ(r.check.components, 1);
  // Two tubes of r = 3 over 4 mm, one of r = 6 over 4 mm, and a transition slab between their volumes.
  const double lo = kPi * 36 * 4 + 2 * kPi * 9 * 6, hi = kPi * 36 * 6 + 2 * kPi * 9 * 4;
  EXPECT_GT(volume(r.mesh), lo);
  EXPECT_LT(volume(r.mesh), hi);
  // One inlet disk, two outlet disks.
  EXPECT_EQ(r.check.boundary_edges, 0);
  EXPECT_GT(count_label(r.mesh, surface_label::outlet), 2 * 90);
}

TEST(LoftBranching, TwoCirclesMerging) {
  std::vector<Section> s = y_sections();
  std::reverse(s.begin(), s.end());
  for (Section& sec : s) sec.plane = Plane::from_normal(sec.plane.origin, -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  // Flipping the normal mirrors plane coordinates (v = n x u): mirror the polygons back so they stay in place.
  for (Section& sec : s)
    for (SectionPolygon& p : sec.polygons) {
      for (Point2& q : p.shape.outer) q.y() = -q.y();
      std::reverse(p.shape.outer.begin(), p.shape.outer.end());
    }
  const BranchingLoftResult r = loft_branching(s);
  expect_certified(r.mesh);
  EXPECT_EQ(r.diagnostics.merges, 1);
  EXPECT_EQ(r.diagnostics.splits, 0);
  EXPECT_EQ(r.check.components, 1);
  const double lo = kPi * 36 * 4 + 2 * kPi * 9 * 6, hi = kPi * 36 * 6 + 2 * kPi * 9 * 4;
  EXPECT_GT(volume(r.mesh), lo);
  EXPECT_LT(volume(r.mesh), hi);
}

TEST(LoftBranching, SideBranchThatEnds) {
  // Main tract z = 0..20 narrowing at z = 8, where a side branch leaves it; the branch ends blind at z = 14.
  std::vector<Section> s;
  for (int i = 0; i <= 10; ++i) {
    const double z = 2.0 * i;
    if (z < 8)
      s.push_back(section_at(z, {poly(circle(0, 0, 6, 160), {}, 1)}));
    else if (z > 14)
      s.push_back(section_at(z, {poly(circle(-1, 0, 5, 140), {}, 1)}));
    else
      s.push_back(section_at(z, {poly(circle(-1, 0, 5, 140), {}, 1), poly(circle(6.5, 0, 1.8, 60), {}, 2)}));
  }
  const BranchingLoftResult r = loft_branching(s);
  expect_certified(r.mesh);
  EXPECT_EQ(r.diagnostics.splits, 1);
  EXPECT_EQ(r.diagnostics.branch_ends, 1);
  EXPECT_EQ(r.check.components, 1);
  // The blind end is a flat cap at z = 14 labelled cap, the side branch wall keeps articulator 2.
  int caps = 0;
  for (int f = 0; f < r.mesh.num_faces(); ++f) {
    if (r.mesh.labels[f] != surface_label::cap) continue;
    ++caps;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.mesh.V(r.mesh.F(f, c), 2), 14.0, 1e-9);
  }
  EXPECT_GT(caps, 0);
  EXPECT_GT(count_label(r.mesh, surface_label::wall(2)), 0);
  // Volume: the tract plus the branch (6 mm of r = 2) within the partition's slab approximations.
  const double branch = kPi * 1.8 * 1.8;
  EXPECT_GT(volume(r.mesh), kPi * (36 * 6 + 25 * 14) + 4 * branch);
  EXPECT_LT(volume(r.mesh), kPi * (36 * 8 + 25 * 12) + 8 * branch);
}

TEST(LoftBranching, HoleThatCloses) {
  // An annulus (outer r = 8, hole r = 3) up to z = 4, a disk from z = 6: the hole (a pillar of tissue) ends
  // flat in the last plane that has it.
  std::vector<Section> s;
  for (int i = 0; i <= 5; ++i) {
    const double z = 2.0 * i;
    if (z <= 4)
      s.push_back(section_at(z, {poly(circle(0, 0, 8, 200), {circle(0, 0, 3, 90)})}));
    else
      s.push_back(section_at(z, {poly(circle(0, 0, 8, 200))}));
  }
  const BranchingLoftResult r = loft_branching(s);
  expect_certified(r.mesh);
  EXPECT_EQ(r.diagnostics.holes_capped, 1);
  EXPECT_EQ(r.check.components, 1);
  const double exact = kPi * (64 * 10 - 9 * 4);
  EXPECT_NEAR(volume(r.mesh), exact, 0.005 * exact);
}

TEST(LoftBranching, HoleThatOpensAndPolygonAppearing) {
  std::vector<Section> s;
  for (int i = 0; i <= 5; ++i) {
    const double z = 2.0 * i;
    std::vector<SectionPolygon> p;
    if (z <= 4)
      p.push_back(poly(circle(0, 0, 8, 200)));
    else
      p.push_back(poly(circle(0, 0, 8, 200), {circle(1, 0, 3, 90)}));
    if (z >= 4) p.push_back(poly(circle(20, 0, 3, 60)));  // appears at z = 4, separate component
    s.push_back(section_at(z, std::move(p)));
  }
  const BranchingLoftResult r = loft_branching(s);
  expect_certified(r.mesh);
  EXPECT_EQ(r.diagnostics.holes_capped, 1);
  EXPECT_EQ(r.diagnostics.branch_starts, 1);
  EXPECT_EQ(r.check.components, 2);
  const double exact = kPi * (64 * 10 - 9 * 4) + kPi * 9 * 6;
  EXPECT_NEAR(volume(r.mesh), exact, 0.005 * exact);
}

TEST(LoftBranching, PocketJoiningNeitherEndIsLeftOut) {
  // A tract r = 6 from z = 0 to 10 and, 15 mm beside it, a small pocket in the planes z = 4 and 6 only (an
  // enclosed slit between two articulators, say): it never reaches the glottis or the lips.
  std::vector<Section> s;
  for (int i = 0; i <= 5; ++i) {
    const double z = 2.0 * i;
    std::vector<SectionPolygon> p{poly(circle(0, 0, 6, 160))};
    if (z == 4 || z == 6) p.push_back(poly(circle(15, 0, 1.5, 40)));
    s.push_back(section_at(z, std::move(p)));
  }
  const BranchingLoftResult r = loft_branching(s);
  expect_certified(r.mesh);
  EXPECT_EQ(r.diagnostics.detached_polygons, 2);
  EXPECT_EQ(r.diagnostics.branch_starts, 0);
  EXPECT_EQ(r.check.components, 1);
  const double cylinder = kPi * 36 * 10;
  EXPECT_NEAR(volume(r.mesh), cylinder, 0.005 * cylinder);
  BranchingLoftOptions keep;
  keep.keep_detached = true;
  const BranchingLoftResult k = loft_branching(s, keep);
  expect_certified(k.mesh);
  EXPECT_EQ(k.diagnostics.detached_polygons, 0);
  EXPECT_EQ(k.check.components, 2);
  EXPECT_NEAR(volume(k.mesh) - volume(r.mesh), kPi * 2.25 * 2, 0.02 * kPi * 2.25 * 2);
  // A pocket of 10 % of the tract's volume is more likely a connection the correspondence missed: kept, and the
  // event says so.
  for (int i = 2; i <= 3; ++i) s[i].polygons.back() = poly(circle(15, 0, 4, 80));
  for (Section& sec : s) update_measures(sec);
  const BranchingLoftResult big = loft_branching(s);
  expect_certified(big.mesh);
  EXPECT_EQ(big.diagnostics.detached_polygons, 0);
  EXPECT_EQ(big.check.components, 2);
  bool said = false;
  for (const std::string& e : big.diagnostics.events) said = said || e.find("kept as a separate component") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(LoftBranching, SimplificationDropsOnlyVerticesWithinTheTolerance) {
  // Contours sampled every 0.016 mm (2000 vertices on r = 5): within 0.005 mm of the chords most vertices go.
  const std::vector<Section> s = cylinder_sections(5.0, 10.0, 3, 2000);
  BranchingLoftOptions none;
  none.simplify_tolerance_mm = 0;
  const BranchingLoftResult full = loft_branching(s, none);
  const BranchingLoftResult r = loft_branching(s);
  expect_certified(r.mesh);
  EXPECT_EQ(full.mesh.num_vertices(), 3 * 2000);
  EXPECT_LT(r.mesh.num_vertices(), 3 * 2000 / 10);
  // Every chord stays within 0.005 mm of the circle: the area lost is below perimeter * 0.005.
  const double v_full = volume(full.mesh), v = volume(r.mesh);
  EXPECT_LT(v, v_full);
  EXPECT_LT(v_full - v, 2 * kPi * 5 * 0.005 * 10);
  for (int i = 0; i < r.mesh.num_vertices(); ++i)
    EXPECT_NEAR(std::hypot(r.mesh.V(i, 0), r.mesh.V(i, 1)), 5.0, 1e-9);
  BranchingLoftOptions bad;
  bad.simplify_tolerance_mm = -1;
  EXPECT_THROW(loft_branching(s, bad), InputError);
}

TEST(LoftBranching, MicroSpikesAreRemoved) {
  // A 10 mm square whose bottom edge carries a spike 0.02 mm long that turns back by 166 degrees (a bridge end
  // snapped past its wall corner): its tip lies 0.02 mm off the chord, beyond the 0.005 mm tolerance, but the
  // spike rule drops it, and the vertex left on the straight edge goes by the tolerance.
  const Ring2 notched{{0, 0}, {4, 0}, {4.04, 0.01}, {4.02, 0}, {10, 0}, {10, 10}, {0, 10}};
  std::vector<Section> s;
  for (double z : {0.0, 2.0}) s.push_back(section_at(z, {poly(notched)}));
  const BranchingLoftResult r = loft_branching(s);
  expect_certified(r.mesh);
  EXPECT_EQ(r.mesh.num_vertices(), 2 * 4);
  EXPECT_NEAR(volume(r.mesh), 200.0, 1e-9);
  BranchingLoftOptions none;
  none.simplify_tolerance_mm = 0;
  EXPECT_EQ(loft_branching(s, none).mesh.num_vertices(), 2 * 7);
}

TEST(Certify, OpenSurfaceIsRefusedWithTheReport) {
  TubeLoftResult r = loft_tube(cylinder_sections(5, 10, 3, 64), tube_opts(32));
  TriMesh open = r.mesh;
  open.F.conservativeResize(open.F.rows() - 1, 3);
  open.labels.conservativeResize(open.F.rows());
  try {
    certify_surface(open, "test surface");
    FAIL() << "an open surface was certified";
  } catch (const RunError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("test surface failed certification"), std::string::npos) << msg;
    EXPECT_NE(msg.find("boundary_edges"), std::string::npos) << msg;
  }
  TriMesh unlabeled = r.mesh;
  unlabeled.labels.resize(0);
  EXPECT_FALSE(check_surface(unlabeled).certified());
}

TEST(Remesh, KeepsLabelsCapsAndCertification) {
  const TubeLoftResult r = loft_tube(cylinder_sections(10.0, 40.0, 11, 200), tube_opts(96));
  const RemeshResult m = remesh_surface(r.mesh, remesh_opts(1.5));
  expect_certified(m.mesh);
  std::set<int> before(r.mesh.labels.begin(), r.mesh.labels.end()), after(m.mesh.labels.begin(), m.mesh.labels.end());
  EXPECT_EQ(before, after);
  EXPECT_NEAR(volume(m.mesh), volume(r.mesh), 0.01 * volume(r.mesh));
  double mean_edge = 0;
  for (int f = 0; f < m.mesh.num_faces(); ++f)
    mean_edge += (m.mesh.V.row(m.mesh.F(f, 0)) - m.mesh.V.row(m.mesh.F(f, 1))).norm();
  mean_edge /= m.mesh.num_faces();
  EXPECT_NEAR(mean_edge, 1.5, 0.5);
  for (int f = 0; f < m.mesh.num_faces(); ++f) {
    if (m.mesh.labels[f] != surface_label::inlet) continue;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.mesh.V(m.mesh.F(f, c), 2), 0.0, 1e-9);
  }
}

TEST(Compare, ConcentricCylindersDifferByTheRadiusStep) {
  const TubeLoftResult a = loft_tube(cylinder_sections(10.0, 30.0, 7), tube_opts(256, false));
  const TubeLoftResult b = loft_tube(cylinder_sections(10.5, 30.0, 7), tube_opts(256, false));
  const SurfaceComparison same = compare_surfaces(a.mesh, a.mesh);
  EXPECT_LT(same.max, 1e-6);
  const SurfaceComparison c = compare_surfaces(a.mesh, b.mesh);
  EXPECT_NEAR(c.a_to_b.max, 0.5, 0.01);    // every wall point of a is 0.5 mm from b's wall
  EXPECT_NEAR(c.max, 0.5, 0.01);           // b's cap rim annulus is at most 0.5 mm from a
  EXPECT_NEAR(c.volume_error, 100.0 / 110.25 - 1.0, 1e-3);
  EXPECT_GT(c.a_to_b.samples, 20000);
  // Wall share of a's area: its samples sit at 0.5 mm, the cap samples at 0.
  const double wall = 2 * kPi * 10 * 30, caps = 2 * kPi * 100;
  EXPECT_NEAR(c.a_to_b.mean, 0.5 * wall / (wall + caps), 0.01);
  EXPECT_TRUE(c.a.closed);
}

TEST(Compare, AreaFunctions) {
  const AreaSamples a{{0, 10, 20, 30}, {100, 220, 330, 50}};
  const AreaSamples b{{0, 20}, {100, 300}};
  const AreaFunctionError e = compare_area_functions(a, b);
  EXPECT_EQ(e.samples, 3);  // s = 30 lies outside b
  EXPECT_NEAR(e.max_abs_mm2, 30.0, 1e-12);
  EXPECT_NEAR(e.mean_abs_mm2, 50.0 / 3, 1e-12);
  EXPECT_NEAR(e.max_rel, 0.1, 1e-12);
  EXPECT_THROW(compare_area_functions({{0}, {1}}, b), InputError);
}

}  // namespace
}  // namespace vtrecon
