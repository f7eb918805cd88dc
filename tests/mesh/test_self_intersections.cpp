// find_self_intersections against a brute-force all-pairs test with the same exact predicates (CGAL Epick), on a
// soup of random triangles of mixed sizes: the grid broad phase must neither miss nor invent a pair.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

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

std::vector<std::pair<int, int>> brute_force(const TriMesh& m) {
  auto tri = [&](int f) {
    auto p = [&](int k) { return K::Point_3(m.V(m.F(f, k), 0), m.V(m.F(f, k), 1), m.V(m.F(f, k), 2)); };
    return K::Triangle_3(p(0), p(1), p(2));
  };
  std::vector<std::pair<int, int>> out;
  for (int f = 0; f < m.F.rows(); ++f)
    for (int g = f + 1; g < m.F.rows(); ++g)
      if (CGAL::do_intersect(tri(f), tri(g))) out.emplace_back(f, g);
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
