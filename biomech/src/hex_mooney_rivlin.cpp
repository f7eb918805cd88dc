#include <vtrecon/biomech/hex_mooney_rivlin.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace vtrecon {

namespace {

constexpr double kXi[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                              {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};

// dN_a/dxi_J at natural point p.
Eigen::Matrix<double, 8, 3> natural_gradient(const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 8, 3> d;
  for (int a = 0; a < 8; ++a) {
    const double s = kXi[a][0], t = kXi[a][1], u = kXi[a][2];
    d(a, 0) = 0.125 * s * (1 + t * p.y()) * (1 + u * p.z());
    d(a, 1) = 0.125 * t * (1 + s * p.x()) * (1 + u * p.z());
    d(a, 2) = 0.125 * u * (1 + s * p.x()) * (1 + t * p.y());
  }
  return d;
}

Eigen::Vector3d gauss_point(int g) {
  const double q = 1.0 / std::sqrt(3.0);
  return {kXi[g][0] * q, kXi[g][1] * q, kXi[g][2] * q};
}

using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec9 = Eigen::Matrix<double, 9, 1>;

// Index of F_iJ in the 9-vector (row-major).
inline int fi(int i, int J) { return 3 * i + J; }

// Deviatoric Mooney-Rivlin (c10, c20 on I1bar) at one Gauss point: energy density, dW/dF and d2W/dF2.
struct PointResult {
  double w;
  Vec9 P;
  Mat9 A;
};

PointResult deviatoric(const Eigen::Matrix3d& F, double J, double c1, double c2, bool derivatives) {
  const double I1 = F.squaredNorm();
  const double Jm23 = std::pow(J, -2.0 / 3.0);
  const double s = Jm23 * I1 - 3.0;
  PointResult r{c1 * s + c2 * s * s, Vec9::Zero(), Mat9::Zero()};
  if (!derivatives) return r;
  const Eigen::Matrix3d H = F.inverse().transpose();
  Vec9 D;
  for (int i = 0; i < 3; ++i)
    for (int J_ = 0; J_ < 3; ++J_) D(fi(i, J_)) = Jm23 * (2 * F(i, J_) - (2.0 / 3.0) * I1 * H(i, J_));
  const double f1 = c1 + 2 * c2 * s, f2 = 2 * c2;
  r.P = f1 * D;
  Mat9 dD;
  for (int i = 0; i < 3; ++i)
    for (int J_ = 0; J_ < 3; ++J_)
      for (int k = 0; k < 3; ++k)
        for (int L = 0; L < 3; ++L) {
          double v = (i == k && J_ == L ? 2.0 : 0.0) - (4.0 / 3.0) * (H(i, J_) * F(k, L) + F(i, J_) * H(k, L)) +
                     (4.0 / 9.0) * I1 * H(i, J_) * H(k, L) + (2.0 / 3.0) * I1 * H(i, L) * H(k, J_);
          dD(fi(i, J_), fi(k, L)) = Jm23 * v;
        }
  r.A = f2 * D * D.transpose() + f1 * dD;
  return r;
}

}  // namespace

HexReference hex_reference(const HexNodes& rest) {
  HexReference ref;
  ref.min_jacobian = std::numeric_limits<double>::infinity();
  for (int g = 0; g < 8; ++g) {
    const Eigen::Matrix<double, 8, 3> dn = natural_gradient(gauss_point(g));
    const Eigen::Matrix3d Jm = rest.transpose() * dn;  // dX_i/dxi_J
    const double det = Jm.determinant();
    ref.min_jacobian = std::min(ref.min_jacobian, det);
    ref.grad[g] = dn * Jm.inverse();
    ref.weight[g] = det;  // Gauss weights are 1 for the 2-point rule
    ref.volume += det;
  }
  return ref;
}

double hex_centre_jacobian(const HexNodes& x) {
  return (x.transpose() * natural_gradient(Eigen::Vector3d::Zero())).determinant();
}

double hex_volume(const HexReference& ref, const HexNodes& x) {
  double v = 0;
  for (int g = 0; g < 8; ++g) v += ref.weight[g] * (x.transpose() * ref.grad[g]).determinant();
  return v;
}

HexEnergy hex_mooney_rivlin(const HexReference& ref, const HexNodes& x, const MooneyRivlin& m, double scale,
                            bool derivatives) {
  HexEnergy out;
  out.gradient.setZero();
  out.hessian.setZero();
  double v = 0;
  Eigen::Matrix<double, 24, 1> dv = Eigen::Matrix<double, 24, 1>::Zero();
  Eigen::Matrix<double, 24, 24> d2v = Eigen::Matrix<double, 24, 24>::Zero();
  for (int g = 0; g < 8; ++g) {
    const Eigen::Matrix<double, 8, 3>& G = ref.grad[g];
    const Eigen::Matrix3d F = x.transpose() * G;
    const double J = F.determinant();
    if (!(J > 0)) {
      out.inverted = true;
      out.energy = std::numeric_limits<double>::infinity();
      return out;
    }
    const double w = ref.weight[g];
    v += w * J;
    const PointResult p = deviatoric(F, J, scale * m.c10, scale * m.c20, derivatives);
    out.energy += w * p.w;
    if (!derivatives) continue;
    // dF_iJ/dx_{a k} = delta_ik G_aJ: gradient_ak = sum_J P_kJ G_aJ; Hessian (a i)(b k) = sum A_{iJ,kL} G_aJ G_bL.
    Eigen::Matrix<double, 9, 24> B = Eigen::Matrix<double, 9, 24>::Zero();
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i)
        for (int J_ = 0; J_ < 3; ++J_) B(fi(i, J_), 3 * a + i) = G(a, J_);
    out.gradient += w * B.transpose() * p.P;
    out.hessian += w * B.transpose() * p.A * B;
    // Volume derivatives: dv/dx_a = w J g_a, d2v/dx_a dx_b = w J (g_a g_b^T - g_b g_a^T), g_a = F^{-T} G_a.
    const Eigen::Matrix<double, 8, 3> gs = G * F.inverse();
    for (int a = 0; a < 8; ++a) {
      dv.segment<3>(3 * a) += w * J * gs.row(a).transpose();
      for (int b = 0; b < 8; ++b)
        d2v.block<3, 3>(3 * a, 3 * b) +=
            w * J * (gs.row(a).transpose() * gs.row(b) - gs.row(b).transpose() * gs.row(a));
    }
  }
  const double Jbar = v / ref.volume;
  out.energy += ref.volume * 0.5 * m.bulk * (Jbar - 1) * (Jbar - 1);
  if (derivatives) {
    const double dU = m.bulk * (Jbar - 1), d2U = m.bulk;
    out.gradient += dU * dv;
    out.hessian += (d2U / ref.volume) * dv * dv.transpose() + dU * d2v;
  }
  return out;
}

}  // namespace vtrecon
