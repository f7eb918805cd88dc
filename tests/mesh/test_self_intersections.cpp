// find_self_intersections against a brute-force all-pairs test with the same exact predicates (CGAL Epick): the grid
// broad phase and the double-precision plane filter in front of the predicates must neither miss nor invent a pair.
// On a soup of random triangles of mixed sizes (no shared corners) and on a crumpled closed surface (neighbours
// sharing vertices and edges fold through each other).
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <array>
#include <cmath>
#include <random>
#include <vtrecon/mesh/self_intersections.hpp>

using namespace vtrecon;

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// n triangles with distinct vertices (no shared corners), centres uniform in a 20 mm cube; most have edges of about
// `small` mm, every tenth is up to 10x larger so that boxes span many cells.
TriMesh soup(int n, double small, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> c(0.0, 20.0), u(-1.0, 1.0);
  TriMesh m;
  m.V.resize(3 * n, 3);
  m.F.resize(n, 3);
  for (int f = 0; f < n; ++f) {
    const double s = (f % 10 == 0 ? 10.0 : 1.0) * small;
    const Eigen::RowVector3d centre(c(rng), c(rng), c(rng));
    for (int k = 0; k < 3; ++k) {
      m.V.row(3 * f + k) = centre + s * Eigen::RowVector3d(u(rng), u(rng), u(rng));
      m.F(f, k) = 3 * f + k;
    }
  }
  return m;
}

// A latitude-longitude sphere (radius 10, `rings` x `sectors` quads split in two, poles fanned) with every vertex
// moved by up to `jitter` mm: with a jitter near the edge length, neighbouring faces fold through each other.
TriMesh crumpled_sphere(int rings, int sectors, double jitter, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TriMesh m;
  const int nv = 2 + (rings - 1) * sectors;
  m.V.resize(nv, 3);
  m.V.row(0) << 0, 0, 10;
  m.V.row(nv - 1) << 0, 0, -10;
  for (int r = 1; r < rings; ++r)
    for (int k = 0; k < sectors; ++k) {
      const double t = 3.14159265358979 * r / rings, p = 2 * 3.14159265358979 * k / sectors;
      m.V.row(1 + (r - 1) * sectors + k) << 10 * std::sin(t) * std::cos(p), 10 * std::sin(t) * std::sin(p),
          10 * std::cos(t);
    }
  for (int v = 0; v < nv; ++v) m.V.row(v) += jitter * Eigen::RowVector3d(u(rng), u(rng), u(rng));
  std::vector<std::array<int, 3>> f;
  auto id = [&](int r, int k) { return 1 + (r - 1) * sectors + (k % sectors); };
  for (int k = 0; k < sectors; ++k) {
    f.push_back({0, id(1, k), id(1, k + 1)});
    f.push_back({nv - 1, id(rings - 1, k + 1), id(rings - 1, k)});
  }
  for (int r = 1; r + 1 < rings; ++r)
    for (int k = 0; k < sectors; ++k) {
      f.push_back({id(r, k), id(r + 1, k), id(r + 1, k + 1)});
      f.push_back({id(r, k), id(r + 1, k + 1), id(r, k + 1)});
    }
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) << f[i][0], f[i][1], f[i][2];
  return m;
}

// Every pair of faces, with the rules find_self_intersections documents: a shared edge counts when the faces fold
// onto each other (coplanar, same side), a shared vertex when the edge opposite it in one face meets the other.
std::vector<std::pair<int, int>> brute_force(const TriMesh& m) {
  auto pt = [&](int v) { return K::Point_3(m.V(v, 0), m.V(v, 1), m.V(v, 2)); };
  auto tri = [&](int f) { return K::Triangle_3(pt(m.F(f, 0)), pt(m.F(f, 1)), pt(m.F(f, 2))); };
  std::vector<std::pair<int, int>> out;
  for (int f = 0; f < m.F.rows(); ++f)
    for (int g = f + 1; g < m.F.rows(); ++g) {
      const int hv[3] = {m.F(f, 0), m.F(f, 1), m.F(f, 2)}, gv[3] = {m.F(g, 0), m.F(g, 1), m.F(g, 2)};
      int shared = 0, si[3], sj[3];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (hv[i] == gv[j]) si[shared] = i, sj[shared] = j, ++shared;
      bool hit;
      if (shared == 2) {
        const K::Point_3 e0 = pt(hv[si[0]]), e1 = pt(hv[si[1]]), ph = pt(hv[3 - si[0] - si[1]]),
                         pg = pt(gv[3 - sj[0] - sj[1]]);
        hit = CGAL::coplanar(e0, e1, ph, pg) && CGAL::coplanar_orientation(e0, e1, ph, pg) == CGAL::POSITIVE;
      } else if (shared == 1) {
        const int i = si[0], j = sj[0];
        hit = CGAL::do_intersect(tri(f), K::Segment_3(pt(gv[(j + 1) % 3]), pt(gv[(j + 2) % 3]))) ||
              CGAL::do_intersect(tri(g), K::Segment_3(pt(hv[(i + 1) % 3]), pt(hv[(i + 2) % 3])));
      } else {
        hit = shared == 3 || CGAL::do_intersect(tri(f), tri(g));
      }
      if (hit) out.emplace_back(f, g);
    }
  return out;
}

}  // namespace

TEST(SelfIntersections, GridBroadPhaseFindsExactlyTheBruteForcePairs) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const TriMesh m = soup(1500, 0.8, seed);
    const auto expected = brute_force(m);
    ASSERT_GT(expected.size(), 50u) << "the soup should have crossings to find";
    EXPECT_EQ(find_self_intersections(m), expected) << "seed " << seed;
  }
}

TEST(SelfIntersections, SkippedFacesAreLeftOut) {
  const TriMesh m = soup(400, 1.5, 9);
  const auto all = brute_force(m);
  ASSERT_FALSE(all.empty());
  std::vector<char> skip(m.F.rows(), 0);
  skip[all[0].first] = 1;
  std::vector<std::pair<int, int>> expected;
  for (const auto& p : all)
    if (p.first != all[0].first && p.second != all[0].first) expected.push_back(p);
  EXPECT_EQ(find_self_intersections(m, &skip), expected);
}

TEST(SelfIntersections, CrumpledSurfaceNeighboursMatchBruteForce) {
  for (const double jitter : {0.3, 0.8}) {
    const TriMesh m = crumpled_sphere(24, 40, jitter, 4);  // 1920 faces, edges about 1.3-1.6 mm
    const auto expected = brute_force(m);
    ASSERT_GT(expected.size(), 20u) << "jitter " << jitter << ": the crumpling should fold some neighbours";
    EXPECT_EQ(find_self_intersections(m), expected) << "jitter " << jitter;
  }
  // Unjittered, the sphere is a clean closed surface.
  EXPECT_TRUE(find_self_intersections(crumpled_sphere(24, 40, 0.0, 4)).empty());
}

TEST(SelfIntersections, SharedEdgeCountsOnlyWhenFoldedFlat) {
  // Faces (0, 1, 2) and (1, 0, 3) share the edge 0-1. Vertex 3 decides: on the same side as 2 in the same plane is a
  // fold (they overlap), on the other side a flat neighbour, slightly off the plane they only meet along the edge.
  auto pair_with = [](double x3, double y3, double z3) {
    TriMesh m;
    m.V.resize(4, 3);
    m.V << 0, 0, 0, 4, 0, 0, 1, 2, 0, x3, y3, z3;
    m.F.resize(2, 3);
    m.F << 0, 1, 2, 1, 0, 3;
    return find_self_intersections(m);
  };
  EXPECT_EQ(pair_with(2, 1, 0), (std::vector<std::pair<int, int>>{{0, 1}}));  // folded flat onto the other face
  EXPECT_TRUE(pair_with(2, -1, 0).empty());                                   // flat neighbour
  EXPECT_TRUE(pair_with(2, 1, 1e-9).empty());                                 // nearly folded, not coplanar
  EXPECT_TRUE(pair_with(2, 1, 0.5).empty());
}
