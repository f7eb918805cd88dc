// Verification of the hexahedral Mooney-Rivlin FEM core: derivatives, patch test, cantilever beam against
// Euler-Bernoulli, and nearly incompressible compression against the analytic Mooney-Rivlin response.
#include <gtest/gtest.h>

#include <cmath>

#include <vtrecon/biomech/hex_mooney_rivlin.hpp>
#include <vtrecon/biomech/quasi_static_solver.hpp>

#include "box_mesh.hpp"

using namespace vtrecon;

TEST(HexMooneyRivlin, GradientAndHessianMatchFiniteDifferences) {
  HexNodes rest;
  rest << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1;
  rest *= 5.0;
  rest(6, 0) += 0.7;  // distorted
  rest(4, 2) -= 0.4;
  const HexReference ref = hex_reference(rest);
  HexNodes x = rest;
  for (int a = 0; a < 8; ++a) x.row(a) += Eigen::RowVector3d(0.3 * std::sin(a), 0.2 * std::cos(2 * a), -0.25 * a / 8.0);
  const MooneyRivlin m{1.0, 0.5, 20.0};
  const HexEnergy h = hex_mooney_rivlin(ref, x, m, 1.7, true);
  const double eps = 1e-6;
  double gerr = 0, herr = 0;
  for (int k = 0; k < 24; ++k) {
    HexNodes xp = x, xm = x;
    xp(k / 3, k % 3) += eps;
    xm(k / 3, k % 3) -= eps;
    const HexEnergy hp = hex_mooney_rivlin(ref, xp, m, 1.7, true), hm = hex_mooney_rivlin(ref, xm, m, 1.7, true);
    gerr = std::max(gerr, std::abs((hp.energy - hm.energy) / (2 * eps) - h.gradient(k)));
    herr = std::max(herr, ((hp.gradient - hm.gradient) / (2 * eps) - h.hessian.col(k)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(gerr, 1e-6 * h.gradient.cwiseAbs().maxCoeff());
  EXPECT_LT(herr, 1e-6 * h.hessian.cwiseAbs().maxCoeff());
  EXPECT_LT((h.hessian - h.hessian.transpose()).cwiseAbs().maxCoeff(), 1e-12 * h.hessian.cwiseAbs().maxCoeff());
}

// An affine deformation is an exact equilibrium of a homogeneous material, and trilinear hexahedra reproduce it:
// with the boundary nodes moved affinely, the free interior nodes must land on the affine map to round-off, on a
// distorted mesh and at finite strain.
TEST(QuasiStatic, PatchTestAffineFieldToMachinePrecision) {
  BoxMesh b = make_box_mesh({10, 10, 10}, {3, 3, 3});
  distort_interior(b, 0.5);
  Eigen::Matrix3d A;
  A << 1.10, 0.05, -0.02, 0.03, 0.95, 0.04, -0.01, 0.02, 1.02;
  const Eigen::RowVector3d c(0.5, -0.3, 0.2);
  QuasiStaticProblem p;
  p.rest = b.nodes;
  p.hexes = b.hexes;
  p.material = {1.037e-3, 0.486e-3, 1.037e-1};
  std::vector<int> interior;
  for (int i = 0; i < b.nodes.rows(); ++i) (b.on_boundary[i] ? p.fixed_nodes : interior).push_back(i);
  p.fixed_positions.resize(static_cast<Eigen::Index>(p.fixed_nodes.size()), 3);
  for (size_t k = 0; k < p.fixed_nodes.size(); ++k)
    p.fixed_positions.row(static_cast<Eigen::Index>(k)) = b.nodes.row(p.fixed_nodes[k]) * A.transpose() + c;
  QuasiStaticSolver solver(p.rest, p.hexes);
  NewtonOptions o;
  o.relative_tolerance = 1e-14;
  o.absolute_tolerance = 1e-16;
  const NewtonResult r = solver.solve(p, b.nodes, o);
  double err = 0;
  for (int i : interior)
    err = std::max(err, (r.positions.row(i) - (b.nodes.row(i) * A.transpose() + c)).norm());
  ASSERT_FALSE(interior.empty());
  EXPECT_LT(err, 1e-12) << "max interior error, mm";
  EXPECT_LE(r.iterations, 10);
}

namespace {

// Tip deflection of a clamped cantilever under a small end load, against P L^3 / (3 E I).
double cantilever_ratio(int nx, int nyz, double nu = 0.0) {
  const double L = 100, h = 10, mu = 1e-3;
  const double E = 2 * mu * (1 + nu), bulk = E / (3 * (1 - 2 * nu));
  BoxMesh b = make_box_mesh({L, h, h}, {nx, nyz, nyz});
  QuasiStaticProblem p;
  p.rest = b.nodes;
  p.hexes = b.hexes;
  p.material = {mu / 2, 0, bulk};
  p.nodal_loads = MatrixX3d::Zero(b.nodes.rows(), 3);
  const double I = h * h * h * h / 12, P = 3 * E * I / (L * L * L) * 0.05;  // 0.05 mm tip deflection (5e-4 L)
  std::vector<int> tip;
  for (int i = 0; i < b.nodes.rows(); ++i) {
    if (b.nodes(i, 0) < 1e-9) p.fixed_nodes.push_back(i);
    if (b.nodes(i, 0) > L - 1e-9) tip.push_back(i);
  }
  p.fixed_positions.resize(static_cast<Eigen::Index>(p.fixed_nodes.size()), 3);
  for (size_t k = 0; k < p.fixed_nodes.size(); ++k) p.fixed_positions.row(static_cast<Eigen::Index>(k)) = b.nodes.row(p.fixed_nodes[k]);
  // Consistent loads of a uniform traction on the bilinear tip face: each face quad gives a quarter to its corners.
  const double dy = h / nyz, dz = h / nyz, q = -P / (h * h);
  for (int i : tip) {
    const bool ey = b.nodes(i, 1) < 1e-9 || b.nodes(i, 1) > h - 1e-9, ez = b.nodes(i, 2) < 1e-9 || b.nodes(i, 2) > h - 1e-9;
    p.nodal_loads(i, 2) = q * dy * dz * (ey ? 0.5 : 1.0) * (ez ? 0.5 : 1.0);
  }
  QuasiStaticSolver solver(p.rest, p.hexes);
  const NewtonResult r = solver.solve(p, b.nodes, {});
  EXPECT_TRUE(r.converged);
  double w = 0;
  for (int i : tip) w += r.positions(i, 2) - b.nodes(i, 2);
  w /= static_cast<double>(tip.size());
  return -w / (P * L * L * L / (3 * E * I));
}

}  // namespace

TEST(QuasiStatic, CantileverMatchesEulerBernoulliWithinTwoPercent) {
  const double ratio = cantilever_ratio(40, 4, 0.3);  // cubic 2.5 mm elements, L/h = 10
  RecordProperty("tip_deflection_over_euler_bernoulli", std::to_string(ratio));
  EXPECT_NEAR(ratio, 1.0, 0.02);
}

// Disabled on purpose: prints docs/biomech.md's cantilever mesh-convergence table (25 solves, ~40 s; no assertion
// beyond convergence). Run: test_biomech_fem --gtest_also_run_disabled_tests --gtest_filter=QuasiStatic.DISABLED_CantileverTable
TEST(QuasiStatic, DISABLED_CantileverTable) {
  for (double nu : {0.0, 0.3, 0.45, 0.49, 0.499})
    for (auto [nx, ny] : std::vector<std::pair<int, int>>{{20, 2}, {40, 2}, {40, 4}, {80, 4}, {80, 8}})
      std::printf("nu %.3f %dx%dx%d %.4f\n", nu, nx, ny, ny, cantilever_ratio(nx, ny, nu));
}

TEST(QuasiStatic, CantileverConvergesUnderRefinement) {
  // Cubic elements halved each time (the error mixes parasitic shear, which needs short elements, and the mean
  // dilatation's softening, which needs several elements through the thickness).
  const double coarse = cantilever_ratio(20, 2, 0.3), mid = cantilever_ratio(40, 4, 0.3), fine = cantilever_ratio(80, 8, 0.3);
  std::printf("cantilever w/w_EB (nu 0.3): 20x2x2 %.4f  40x4x4 %.4f  80x8x8 %.4f\n", coarse, mid, fine);
  EXPECT_LT(std::abs(mid - 1), std::abs(coarse - 1));
  EXPECT_LT(std::abs(fine - 1), std::abs(mid - 1));
}

// Unconfined compression of a nearly incompressible block (bulk = 1000 mu) to 90 % height, frictionless plates:
// the force must match the incompressible Mooney-Rivlin value (a locking element would be several times stiffer)
// and the volume must stay.
TEST(QuasiStatic, IncompressibleBlockCompressionNoLocking) {
  const double H = 10, c10 = 1.037e-3, c20 = 0.486e-3, lambda = 0.9;
  BoxMesh b = make_box_mesh({H, H, H}, {4, 4, 4});
  QuasiStaticProblem p;
  p.rest = b.nodes;
  p.hexes = b.hexes;
  p.material = {c10, c20, 1000 * 2 * c10};
  std::vector<int> top;
  for (int i = 0; i < b.nodes.rows(); ++i) {
    const Eigen::RowVector3d X = b.nodes.row(i);
    const bool bottom = X.z() < 1e-9, is_top = X.z() > H - 1e-9;
    if (!bottom && !is_top) continue;
    if (is_top) top.push_back(i);
    p.fixed_nodes.push_back(i);
    // Plates fix z; the corner node at the origin line also pins x and y, one more node pins y (no rigid motion).
    const bool pin_x = X.x() < 1e-9 && X.y() < 1e-9, pin_y = X.y() < 1e-9 && (X.x() < 1e-9 || X.x() > H - 1e-9);
    p.fixed_axes.push_back({pin_x && bottom, pin_y && bottom, true});
    Eigen::RowVector3d target = X;
    if (is_top) target.z() = lambda * H;
    p.fixed_positions.conservativeResize(static_cast<Eigen::Index>(p.fixed_nodes.size()), 3);
    p.fixed_positions.row(p.fixed_positions.rows() - 1) = target;
  }
  QuasiStaticSolver solver(p.rest, p.hexes);
  const NewtonResult r = solver.solve(p, b.nodes, {});
  ASSERT_TRUE(r.converged);
  const MatrixX3d g = solver.gradient(p, r.positions);
  double force = 0;
  for (int i : top) force += g(i, 2);  // reaction of the top plate, N (negative: pushing down)
  const double I1 = lambda * lambda + 2 / lambda;
  const double nominal = (c10 + 2 * c20 * (I1 - 3)) * (2 * lambda - 2 / (lambda * lambda));
  const double analytic = nominal * H * H;
  const double vol = solver.volume(r.positions) / solver.rest_volume();
  std::printf("compression: force %.6g N (analytic %.6g N), volume ratio %.6f\n", force, analytic, vol);
  EXPECT_NEAR(vol, 1.0, 0.005);
  EXPECT_NEAR(force / analytic, 1.0, 0.02);
}
