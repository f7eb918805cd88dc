#include <vtrecon/biomech/make_phantom.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>

#include "phantom_boolean.hpp"

namespace vtrecon {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kBend = kPi / 2.0;  // bend angle

double deg2rad(double d) { return d * kPi / 180.0; }
double wrap_positive(double a) {  // into [0, 2 pi)
  a = std::fmod(a, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}
double smoothstep(double x, double e0, double e1) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Superellipse |x/a|^n + |y/b|^n = 1.
struct Shape {
  double a = 1, b = 1, n = 2;
  double radius(double psi) const {  // polar radius at polar angle psi
    const double c = std::abs(std::cos(psi)) / a, s = std::abs(std::sin(psi)) / b;
    return std::pow(std::pow(c, n) + std::pow(s, n), -1.0 / n);
  }
  Eigen::Vector2d at(double psi) const { return radius(psi) * Eigen::Vector2d(std::cos(psi), std::sin(psi)); }
  // Sampling parameter: uniform in t is the eccentric-angle sampling of an ellipse, denser where it is curved.
  double t_of_psi(double psi) const { return std::atan2(a * std::sin(psi), b * std::cos(psi)); }
  double psi_of_t(double t) const { return std::atan2(b * std::sin(t), a * std::cos(t)); }
  bool inside(double u, double v) const {
    return std::pow(std::abs(u) / a, n) + std::pow(std::abs(v) / b, n) <= 1.0;
  }
};

double superellipse_k(double n) {  // area = k(n) * a * b
  const double g1 = std::tgamma(1.0 + 1.0 / n), g2 = std::tgamma(1.0 + 2.0 / n);
  return 4.0 * g1 * g1 / g2;
}

// The designed tract: midline, wall and tissue shapes as functions of s.
struct Tract {
  AreaFunction af;
  PhantomMidline ml;
  double tissue = 10;

  double L() const { return af.length_mm; }
  double aspect(double s) const {  // lateral / vertical half-width: round larynx, wide flat mouth, wider lips
    return 1.2 + 0.2 * smoothstep(s, 12, 28) + 0.8 * smoothstep(s, ml.bend_begin() - 10, ml.bend_end()) +
           0.8 * smoothstep(s, L() - 20, L() - 4);
  }
  double exponent(double s) const {  // ellipse in the pharynx, rounded rectangle in the mouth
    return 2.0 + 0.6 * smoothstep(s, ml.bend_begin() - 10, ml.bend_end());
  }
  Shape wall(double s) const {
    Shape sh;
    sh.n = exponent(s);
    const double asp = aspect(s);
    sh.b = std::sqrt(af.area_at(s) / (asp * superellipse_k(sh.n)));
    sh.a = asp * sh.b;
    return sh;
  }
  Shape outer(double s) const {
    Shape sh = wall(s);
    sh.a += tissue;
    sh.b += tissue;
    return sh;
  }
  Eigen::Vector3d at(double s, const Eigen::Vector2d& uv) const {
    return ml.point(s) + uv.x() * ml.lateral() + uv.y() * ml.normal(s);
  }
};

// Longitudinal landmarks of the layout.
struct Layout {
  double s_lx = 20;   // larynx ring | pharynx wall and tongue
  double s_v0 = 0;    // pharynx wall | velum (straight pharynx, below the bend)
  double s_v1 = 0;    // velum | hard palate and mandible (straight oral part, after the bend)
  double s_lp = 0;    // | lips ring
};

struct Piece {
  double phi_lo = 0, phi_hi = 0;           // degrees, phi_lo < phi_hi (ring: unused)
  double off_lo = 0, off_hi = 0;           // perpendicular offsets of the angular sides, + = retreat
};

struct ArtDef {
  std::string name;
  Role role;
  bool ring = false;
  double s_lo = 0, s_hi = 0;
  double off_s_lo = 0, off_s_hi = 0;       // + = retreat
  std::vector<Piece> pieces;
  double h_s = 1.5;                        // station spacing, mm (at resolution 1)
  int cols = 32;                           // columns per piece (at resolution 1)
  int layers = 2;
};

struct SeamDef {
  std::string name, kind, fixed, moving;
  bool longitudinal;
  double where;  // s (longitudinal) or angle in degrees
};

bool same_angle(double a, double b) { return std::abs(std::remainder(a - b, 360.0)) < 1e-9; }

std::vector<SeamDef> seam_defs(const Layout& lay) {
  return {
      {"tongue-pharynx_left", "gap", "tongue", "pharynx", false, 30},
      {"tongue-pharynx_right", "gap", "tongue", "pharynx", false, 150},
      {"tongue-velum_left", "overlap", "tongue", "velum", false, 30},
      {"tongue-velum_right", "overlap", "tongue", "velum", false, 150},
      {"tongue-mandible_left", "overlap", "tongue", "mandible", false, 30},
      {"tongue-mandible_right", "overlap", "tongue", "mandible", false, 150},
      {"palate-mandible_left", "gap", "hard_palate", "mandible", false, 330},
      {"palate-mandible_right", "gap", "hard_palate", "mandible", false, 210},
      {"larynx-pharynx", "gap", "larynx", "pharynx", true, lay.s_lx},
      {"larynx-tongue", "overlap", "larynx", "tongue", true, lay.s_lx},
      {"pharynx-velum", "gap", "velum", "pharynx", true, lay.s_v0},
      {"velum-palate", "overlap", "velum", "hard_palate", true, lay.s_v1},
      {"velum-mandible", "gap", "velum", "mandible", true, lay.s_v1},
      {"tongue-lips", "gap", "lips", "tongue", true, lay.s_lp},
      {"palate-lips", "overlap", "lips", "hard_palate", true, lay.s_lp},
      {"mandible-lips", "overlap", "lips", "mandible", true, lay.s_lp},
  };
}

std::vector<ArtDef> articulator_defs(const Tract& tr, const Layout& lay) {
  const double L = tr.L();
  // Resolutions differ on purpose, so that neighbours' vertices never line up.
  return {
      {"larynx", Role::larynx, true, 0, lay.s_lx, 0, 0, {Piece{}}, 1.1, 88, 2},
      {"pharynx", Role::pharynx, false, lay.s_lx, lay.s_v0, 0, 0, {Piece{150, 390}}, 1.35, 76, 3},
      {"velum", Role::velum, false, lay.s_v0, lay.s_v1, 0, 0, {Piece{150, 390}}, 1.25, 70, 2},
      {"tongue", Role::tongue, false, lay.s_lx, lay.s_lp, 0, 0, {Piece{30, 150}}, 1.45, 44, 3},
      {"hard_palate", Role::hard_palate, false, lay.s_v1, lay.s_lp, 0, 0, {Piece{210, 330}}, 1.6, 38, 2},
      {"mandible", Role::mandible, false, lay.s_v1, lay.s_lp, 0, 0, {Piece{-30, 30}, Piece{150, 210}}, 1.5, 22, 2},
      {"lips", Role::lips, true, lay.s_lp, L, 0, 0, {Piece{}}, 1.05, 100, 2},
  };
}

int find_art(const std::vector<ArtDef>& arts, const std::string& name) {
  for (size_t k = 0; k < arts.size(); ++k)
    if (arts[k].name == name) return static_cast<int>(k);
  return -1;
}

// Polar angle on `sh` where the line parallel to the ray at phi, shifted by delta towards side sigma (+1: the
// side of larger angles), meets the curve.
double seam_line_angle(const Shape& sh, double phi, double delta, int sigma, const std::string& seam) {
  auto g = [&](double x) { return sh.radius(phi + sigma * x) * std::sin(x) - delta; };
  double lo = -1.2, hi = 1.2;
  if (!(g(lo) < 0 && g(hi) > 0)) {
    throw InputError("phantom: the gap/overlap of " + std::to_string(std::abs(delta)) + " mm at seam " + seam +
                     " is wider than the tube there (half-width ~" + std::to_string(sh.radius(phi)) + " mm)");
  }
  for (int it = 0; it < 60; ++it) {
    const double m = 0.5 * (lo + hi);
    (g(m) < 0 ? lo : hi) = m;
  }
  return phi + sigma * 0.5 * (lo + hi);
}

// Surface of a structured solid lattice (i in [0, ni], j in [0, nj] or periodic over nj columns, k in [0, nk]);
// pos(i, j, k) is called once per boundary lattice point. Faces come out consistently oriented; the caller fixes
// the global sign.
TriMesh lattice_surface(int ni, int nj, int nk, bool periodic,
                        const std::function<Eigen::Vector3d(int, int, int)>& pos) {
  const int nJ = periodic ? nj : nj + 1;
  std::vector<int> index(static_cast<size_t>(ni + 1) * nJ * (nk + 1), -1);
  std::vector<Eigen::Vector3d> verts;
  auto vid = [&](int i, int j, int k) {
    if (periodic) j = ((j % nj) + nj) % nj;
    int& slot = index[(static_cast<size_t>(i) * nJ + j) * (nk + 1) + k];
    if (slot < 0) {
      slot = static_cast<int>(verts.size());
      verts.push_back(pos(i, j, k));
    }
    return slot;
  };
  std::vector<Eigen::Vector3i> faces;
  // Quad (a, b, c, d) counter-clockwise about the normal `flip ? -n : n`.
  auto quad = [&](int a, int b, int c, int d, bool flip) {
    if (flip) std::swap(b, d);
    faces.emplace_back(a, b, c);
    faces.emplace_back(a, c, d);
  };
  const int jq = periodic ? nj : nj;  // number of column intervals
  for (int i = 0; i < ni; ++i)
    for (int j = 0; j < jq; ++j) {
      quad(vid(i, j, 0), vid(i + 1, j, 0), vid(i + 1, j + 1, 0), vid(i, j + 1, 0), true);
      quad(vid(i, j, nk), vid(i + 1, j, nk), vid(i + 1, j + 1, nk), vid(i, j + 1, nk), false);
    }
  for (int j = 0; j < jq; ++j)
    for (int k = 0; k < nk; ++k) {
      quad(vid(0, j, k), vid(0, j + 1, k), vid(0, j + 1, k + 1), vid(0, j, k + 1), true);
      quad(vid(ni, j, k), vid(ni, j + 1, k), vid(ni, j + 1, k + 1), vid(ni, j, k + 1), false);
    }
  if (!periodic) {
    for (int k = 0; k < nk; ++k)
      for (int i = 0; i < ni; ++i) {
        quad(vid(i, 0, k), vid(i, 0, k + 1), vid(i + 1, 0, k + 1), vid(i + 1, 0, k), true);
        quad(vid(i, nj, k), vid(i, nj, k + 1), vid(i + 1, nj, k + 1), vid(i + 1, nj, k), false);
      }
  }
  TriMesh m;
  m.V.resize(static_cast<int>(verts.size()), 3);
  for (size_t v = 0; v < verts.size(); ++v) m.V.row(static_cast<int>(v)) = verts[v].transpose();
  m.F.resize(static_cast<int>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) m.F.row(static_cast<int>(f)) = faces[f].transpose();
  return m;
}

// Closed tube: rings wall(i, j) (j periodic over nj), caps fanned about centre(i) at i = 0 and i = ni.
TriMesh tube_surface(int ni, int nj, const std::function<Eigen::Vector3d(int, int)>& wall,
                     const std::function<Eigen::Vector3d(int)>& centre) {
  TriMesh m;
  const int nv = (ni + 1) * nj + 2;
  m.V.resize(nv, 3);
  for (int i = 0; i <= ni; ++i)
    for (int j = 0; j < nj; ++j) m.V.row(i * nj + j) = wall(i, j).transpose();
  const int c0 = (ni + 1) * nj, c1 = c0 + 1;
  m.V.row(c0) = centre(0).transpose();
  m.V.row(c1) = centre(ni).transpose();
  m.F.resize(2 * ni * nj + 2 * nj, 3);
  int f = 0;
  for (int i = 0; i < ni; ++i)
    for (int j = 0; j < nj; ++j) {
      const int a = i * nj + j, b = i * nj + (j + 1) % nj, c = (i + 1) * nj + (j + 1) % nj, d = (i + 1) * nj + j;
      m.F.row(f++) << a, b, c;
      m.F.row(f++) << a, c, d;
    }
  for (int j = 0; j < nj; ++j) {
    m.F.row(f++) << c0, (j + 1) % nj, j;
    m.F.row(f++) << c1, ni * nj + j, ni * nj + (j + 1) % nj;
  }
  return m;
}

void orient_outward(TriMesh& m) {
  if (detail::enclosed_volume(m) < 0) m.F.col(1).swap(m.F.col(2));
}

void append(TriMesh& dst, const TriMesh& src) {
  const int nv = dst.num_vertices(), nf = dst.num_faces();
  dst.V.conservativeResize(nv + src.num_vertices(), 3);
  dst.V.bottomRows(src.num_vertices()) = src.V;
  dst.F.conservativeResize(nf + src.num_faces(), 3);
  dst.F.bottomRows(src.num_faces()) = src.F.array() + nv;
}

void transform_mesh(TriMesh& m, const Eigen::Matrix4d& M) {
  for (int i = 0; i < m.V.rows(); ++i) {
    const Eigen::Vector3d p = m.V.row(i).transpose();
    m.V.row(i) = (M.topLeftCorner<3, 3>() * p + M.topRightCorner<3, 1>()).transpose();
  }
}

Eigen::Vector3d xform_point(const Eigen::Matrix4d& M, const Eigen::Vector3d& p) {
  return M.topLeftCorner<3, 3>() * p + M.topRightCorner<3, 1>();
}

uint64_t mix(uint64_t x) {  // splitmix64
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
double hash_uniform(uint64_t seed, uint64_t a, uint64_t b, uint64_t c, uint64_t d) {  // in [-1, 1)
  const uint64_t h = mix(mix(mix(mix(mix(seed) ^ a) ^ b) ^ c) ^ d);
  return (h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

struct PocketSpec {
  std::string name, family;
  int axis;  // 0: +u, 1: -u, 2: +v
  double s0, s_open, s1, half_across, wall, depth, penetrate;
};

std::vector<PocketSpec> pocket_specs(const Tract& tr, const Layout& lay, const std::vector<std::string>& branches) {
  std::vector<PocketSpec> out;
  auto want = [&](const std::string& f) { return std::find(branches.begin(), branches.end(), f) != branches.end(); };
  // Offsets of 0.3 mm keep pocket ends off the seam planes and mesh rings (generic position for the booleans).
  if (want("piriform")) {
    out.push_back({"piriform_left", "piriform", 0, 4.3, 16.3, 22.3, 3.5, 1.5, 5.5, 1.5});
    out.push_back({"piriform_right", "piriform", 1, 4.3, 16.3, 22.3, 3.5, 1.5, 5.5, 1.5});
  }
  if (want("vallecula")) out.push_back({"vallecula", "vallecula", 2, lay.s_lx + 4.3, lay.s_lx + 12.3, lay.s_lx + 16.3, 6.0, 1.5, 5.0, 1.5});
  if (want("sublingual")) {
    const double s1 = lay.s_lp - 6.3;
    out.push_back({"sublingual", "sublingual", 2, s1 - 20.0, s1 - 5.0, s1, 8.0, 1.5, 5.0, 1.5});
  }
  if (want("interdental")) {
    const double s1 = lay.s_lp - 4.3, s0 = std::max(s1 - 30.0, lay.s_v1 + 3.3);
    out.push_back({"interdental_left", "interdental", 0, s0, s1 - 8.0, s1, 2.5, 1.5, 4.0, 1.5});
    out.push_back({"interdental_right", "interdental", 1, s0, s1 - 8.0, s1, 2.5, 1.5, 4.0, 1.5});
  }
  return out;
}

// Cross-section of a pocket at s in section coordinates (a rounded rectangle, superellipse exponent 4).
Eigen::Vector2d pocket_point(const Tract& tr, const PocketSpec& p, double s, double t) {
  const Shape w = tr.wall(s);
  const double e = p.axis == 2 ? w.b : w.a;
  const double closed_in = e + p.wall, open_in = e - p.penetrate;
  const double in = closed_in + (open_in - closed_in) * std::clamp((s - p.s_open) / 1.5, 0.0, 1.0);
  const double out = e + p.wall + p.depth;
  const double mid = 0.5 * (in + out), hd = 0.5 * (out - in);
  auto f = [](double x) { return std::copysign(std::sqrt(std::abs(x)), x); };
  const double along = mid + hd * f(std::cos(t)), across = p.half_across * f(std::sin(t));
  if (p.axis == 0) return {along, across};
  if (p.axis == 1) return {-along, -across};
  return {-across, along};
}

Eigen::Vector2d pocket_centre(const Tract& tr, const PocketSpec& p, double s) {
  const Eigen::Vector2d a = pocket_point(tr, p, s, 0.0), b = pocket_point(tr, p, s, kPi);
  return 0.5 * (a + b);
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------------
double PhantomMidline::length() const { return pharynx_mm + bend_radius_mm * kBend + oral_mm; }
double PhantomMidline::bend_end() const { return pharynx_mm + bend_radius_mm * kBend; }

Eigen::Vector3d PhantomMidline::point(double s) const {
  const double R = bend_radius_mm;
  if (s <= pharynx_mm) return {0, 0, s};
  if (s <= bend_end()) {
    const double a = (s - pharynx_mm) / R;
    return {0, R - R * std::cos(a), pharynx_mm + R * std::sin(a)};
  }
  return {0, R + (s - bend_end()), pharynx_mm + R};
}
Eigen::Vector3d PhantomMidline::tangent(double s) const {
  const double a = std::clamp((s - pharynx_mm) / bend_radius_mm, 0.0, kBend);
  return {0, std::sin(a), std::cos(a)};
}
Eigen::Vector3d PhantomMidline::normal(double s) const {
  const double a = std::clamp((s - pharynx_mm) / bend_radius_mm, 0.0, kBend);
  return {0, std::cos(a), -std::sin(a)};
}
Eigen::Vector3d PhantomMidline::to_tube(const Eigen::Vector3d& p) const {
  const double R = bend_radius_mm, y = p.y(), z = p.z();
  if (z <= pharynx_mm && y < R) return {z, p.x(), y};
  if (y >= R && z > pharynx_mm) return {bend_end() + (y - R), p.x(), pharynx_mm + R - z};
  if (z <= pharynx_mm) return {z, p.x(), y};  // below the bend and in front of its centre: pharynx extension
  const double dy = R - y, dz = z - pharynx_mm;
  return {pharynx_mm + R * std::atan2(dz, dy), p.x(), R - std::hypot(dy, dz)};
}

Eigen::Vector3d PhantomResult::to_tube(const Eigen::Vector3d& p) const {
  const Eigen::Matrix3d Rt = placement.topLeftCorner<3, 3>().transpose();
  return midline.to_tube(Rt * (p - placement.topRightCorner<3, 1>()));
}

bool PhantomResult::in_block(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d suv = to_tube(p);
  if (suv.x() < 0 || suv.x() > midline.length()) return false;
  Tract tr{area_function, midline, tissue_mm};
  return tr.outer(suv.x()).inside(suv.y(), suv.z());
}

std::vector<std::pair<std::string, std::string>> phantom_seam_names() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& s : seam_defs(Layout{})) out.emplace_back(s.name, s.kind);
  return out;
}

std::vector<std::string> phantom_branch_names() { return {"piriform", "vallecula", "sublingual", "interdental"}; }

PhantomResult make_phantom(const PhantomOptions& opt, const std::function<void(double)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  auto report = [&](double f) {
    if (progress) progress(f);
  };
  // ---- validate options
  auto finite_nonneg = [](double x) { return std::isfinite(x) && x >= 0; };
  if (!finite_nonneg(opt.gap_mm)) throw InputError("phantom: --gap must be >= 0 mm, found " + std::to_string(opt.gap_mm));
  if (!finite_nonneg(opt.overlap_mm))
    throw InputError("phantom: --overlap must be >= 0 mm, found " + std::to_string(opt.overlap_mm));
  if (!(std::isfinite(opt.tissue_mm) && opt.tissue_mm >= 8.0 && opt.tissue_mm <= 30.0))
    throw InputError("phantom: tissue thickness must be in [8, 30] mm, found " + std::to_string(opt.tissue_mm));
  if (!(std::isfinite(opt.resolution) && opt.resolution >= 0.25 && opt.resolution <= 8.0))
    throw InputError("phantom: --resolution must be in [0.25, 8], found " + std::to_string(opt.resolution));
  if (!(finite_nonneg(opt.noise_mm) && opt.noise_mm <= 0.3))
    throw InputError("phantom: --noise must be in [0, 0.3] mm, found " + std::to_string(opt.noise_mm));
  if (!(std::isfinite(opt.bend_radius_mm) && opt.bend_radius_mm >= 0))
    throw InputError("phantom: bend radius must be >= 0 mm (0 = automatic)");
  if (!opt.placement.allFinite()) throw InputError("phantom: placement transform has non-finite entries");
  {
    const Eigen::Matrix3d Rm = opt.placement.topLeftCorner<3, 3>();
    if ((Rm.transpose() * Rm - Eigen::Matrix3d::Identity()).norm() > 1e-6 || Rm.determinant() < 0)
      throw InputError("phantom: placement must be a rigid transform (rotation + translation)");
  }
  for (const auto& b : opt.branches) {
    const auto names = phantom_branch_names();
    if (std::find(names.begin(), names.end(), b) == names.end())
      throw InputError("phantom: unknown branch \"" + b + "\"; expected piriform, vallecula, sublingual, interdental or all");
  }
  // Gaps and overlaps: the largest must leave tissue (thickness) and tube (checked at the seams below).
  const double max_defect = std::max(opt.gap_mm, opt.overlap_mm);
  for (const auto& s : opt.seams) {
    if (s.kind != "gap" && s.kind != "overlap")
      throw InputError("phantom: seam " + s.seam + ": kind must be gap or overlap, found \"" + s.kind + "\"");
    if (!finite_nonneg(s.value_mm))
      throw InputError("phantom: seam " + s.seam + ": value must be >= 0 mm, found " + std::to_string(s.value_mm));
    bool known = false;
    for (const auto& [n, k] : phantom_seam_names()) known |= (n == s.seam || n.rfind(s.seam + "_", 0) == 0);
    if (!known) throw InputError("phantom: unknown seam \"" + s.seam + "\" (see `vtrecon phantom --list-seams`)");
  }
  double max_seam = max_defect;
  for (const auto& s : opt.seams) max_seam = std::max(max_seam, s.value_mm);
  if (max_seam >= opt.tissue_mm / 2)
    throw InputError("phantom: a gap/overlap of " + std::to_string(max_seam) + " mm is wider than the tissue allows (< " +
                     std::to_string(opt.tissue_mm / 2) + " mm, half the tissue thickness)");

  // ---- tract and midline
  Tract tr;
  tr.af = opt.area_function.s_mm.empty() ? area_function_preset("a") : opt.area_function;
  tr.tissue = opt.tissue_mm;
  const double L = tr.L();
  if (!(L >= 120.0 && L <= 260.0))
    throw InputError("phantom: tract length " + std::to_string(L) + " mm out of range; expected 120..260 mm");
  double R = opt.bend_radius_mm > 0 ? opt.bend_radius_mm : 25.0;
  for (int it = 0; it < 4; ++it) {
    tr.ml.bend_radius_mm = R;
    tr.ml.oral_mm = 0.41 * L;
    tr.ml.pharynx_mm = L - tr.ml.oral_mm - R * kBend;
    if (tr.ml.pharynx_mm < 45.0)
      throw InputError("phantom: bend radius " + std::to_string(R) + " mm leaves too short a pharynx for a " +
                       std::to_string(L) + " mm tract");
    // In the bend, wall + tissue must stay inside the bend radius or the swept block folds over itself.
    double need = 0;
    for (double s = tr.ml.bend_begin() - 5; s <= tr.ml.bend_end() + 5; s += 0.5) need = std::max(need, tr.outer(s).b);
    need *= 1.15;
    if (need <= R) break;
    if (opt.bend_radius_mm > 0)
      throw InputError("phantom: bend radius " + std::to_string(R) + " mm is too small for this area function (needs > " +
                       std::to_string(need) + " mm: half-depth of the section plus tissue)");
    R = need;
  }
  Layout lay;
  lay.s_lx = 20.0;
  lay.s_v0 = tr.ml.bend_begin() - 8.0;
  lay.s_v1 = tr.ml.bend_end() + 12.0;
  lay.s_lp = L - 12.0;

  std::vector<ArtDef> arts = articulator_defs(tr, lay);
  const std::vector<SeamDef> sdefs = seam_defs(lay);

  PhantomResult res;
  res.midline = tr.ml;
  res.tissue_mm = tr.tissue;
  res.area_function = tr.af;
  res.placement = opt.placement;

  // ---- seams: the moving articulator's side is offset (+g retreat, -d advance)
  for (const auto& sd : sdefs) {
    PhantomSeam ps;
    ps.name = sd.name;
    ps.kind = sd.kind;
    ps.value_mm = sd.kind == "gap" ? opt.gap_mm : opt.overlap_mm;
    for (const auto& s : opt.seams)
      if (s.seam == sd.name || sd.name.rfind(s.seam + "_", 0) == 0) {
        ps.kind = s.kind;
        ps.value_mm = s.value_mm;
      }
    ps.fixed = find_art(arts, sd.fixed);
    ps.moving = find_art(arts, sd.moving);
    ps.longitudinal = sd.longitudinal;
    const double off = ps.kind == "gap" ? ps.value_mm : -ps.value_mm;
    ArtDef& mv = arts[ps.moving];
    if (sd.longitudinal) {
      ps.s_mm = sd.where;
      if (std::abs(mv.s_lo - sd.where) < 1e-9) mv.off_s_lo = off;
      else mv.off_s_hi = off;
      ps.s_begin_mm = ps.s_end_mm = sd.where;
    } else {
      ps.angle_deg = sd.where;
      for (auto& pc : mv.pieces) {
        if (same_angle(pc.phi_lo, sd.where)) pc.off_lo = off;
        if (same_angle(pc.phi_hi, sd.where)) pc.off_hi = off;
      }
      ps.s_begin_mm = std::max(mv.s_lo, arts[ps.fixed].s_lo);
      ps.s_end_mm = std::min(mv.s_hi, arts[ps.fixed].s_hi);
    }
    res.seams.push_back(ps);
  }

  // ---- counts (fixed across a sequence)
  const double rs = opt.resolution;
  if (opt.counts) {
    if (opt.counts->stations.size() != arts.size() || opt.counts->columns.size() != arts.size())
      throw InputError("phantom: the given counts do not match the articulator layout");
    res.counts = *opt.counts;
  } else {
    for (const auto& a : arts) {
      res.counts.stations.push_back(std::max(2, static_cast<int>(std::ceil((a.s_hi - a.s_lo) * rs / a.h_s))));
      res.counts.columns.push_back(std::max(4, static_cast<int>(std::ceil(a.cols * rs))));
    }
    // Rings sit on every section centre of the area function (its kinks), with uniform rings between.
    std::vector<double> knots = {0.0};
    knots.insert(knots.end(), tr.af.s_mm.begin(), tr.af.s_mm.end());
    knots.push_back(L);
    for (size_t k = 1; k < knots.size(); ++k)
      res.counts.cavity_intervals.push_back(std::max(1, static_cast<int>(std::ceil((knots[k] - knots[k - 1]) * rs / 0.9))));
    res.counts.cavity_stations = 0;
    for (int m : res.counts.cavity_intervals) res.counts.cavity_stations += m;
    res.counts.cavity_columns = std::max(16, static_cast<int>(std::ceil(112 * rs)));
  }
  report(0.05);

  // ---- articulators
  for (size_t ka = 0; ka < arts.size(); ++ka) {
    const ArtDef& ad = arts[ka];
    const double s_lo = ad.s_lo + ad.off_s_lo, s_hi = ad.s_hi - ad.off_s_hi;
    if (!(s_hi - s_lo > 2.0)) throw InputError("phantom: the gaps/overlaps leave articulator " + ad.name + " no length");
    const int ni = res.counts.stations[ka], nj = res.counts.columns[ka], nk = ad.layers;
    TriMesh mesh;
    for (size_t kp = 0; kp < ad.pieces.size(); ++kp) {
      const Piece& pc = ad.pieces[kp];
      // Per-station column angles of wall and outer curve (computed once per station).
      std::vector<std::vector<Eigen::Vector2d>> wall_pts(ni + 1), outer_pts(ni + 1);
      for (int i = 0; i <= ni; ++i) {
        const double s = s_lo + (s_hi - s_lo) * i / ni;
        const Shape W = tr.wall(s), O = tr.outer(s);
        wall_pts[i].resize(nj + 1);
        outer_pts[i].resize(nj + 1);
        if (ad.ring) {
          for (int j = 0; j < nj; ++j) {
            const double psi = W.psi_of_t(kTwoPi * j / nj);
            wall_pts[i][j] = W.at(psi);
            outer_pts[i][j] = O.at(psi);
          }
          continue;
        }
        const std::string seam_lo = ad.name + " side at " + std::to_string(static_cast<int>(pc.phi_lo)) + " deg";
        const std::string seam_hi = ad.name + " side at " + std::to_string(static_cast<int>(pc.phi_hi)) + " deg";
        const double plo = deg2rad(pc.phi_lo), phi = deg2rad(pc.phi_hi);
        const double w_lo = seam_line_angle(W, plo, pc.off_lo, +1, seam_lo);
        const double w_hi = seam_line_angle(W, phi, pc.off_hi, -1, seam_hi);
        const double o_lo = seam_line_angle(O, plo, pc.off_lo, +1, seam_lo);
        const double o_hi = seam_line_angle(O, phi, pc.off_hi, -1, seam_hi);
        if (!(w_hi - w_lo > deg2rad(5.0)))
          throw InputError("phantom: the gaps/overlaps leave articulator " + ad.name + " no width at the wall");
        const double t_lo = W.t_of_psi(w_lo);
        const double t_span = wrap_positive(W.t_of_psi(w_hi) - t_lo);
        for (int j = 0; j <= nj; ++j) {
          double psi = j == 0 ? w_lo : j == nj ? w_hi : w_lo + wrap_positive(W.psi_of_t(t_lo + t_span * j / nj) - w_lo);
          const double f = (psi - w_lo) / (w_hi - w_lo);
          wall_pts[i][j] = W.at(psi);
          outer_pts[i][j] = O.at(o_lo + f * (o_hi - o_lo));
        }
      }
      TriMesh piece = lattice_surface(ni, nj, nk, ad.ring, [&](int i, int j, int k) {
        const double s = s_lo + (s_hi - s_lo) * i / ni;
        Eigen::Vector2d uv = wall_pts[i][j] + (static_cast<double>(k) / nk) * (outer_pts[i][j] - wall_pts[i][j]);
        if (opt.noise_mm > 0 && k > 0) {
          uv += opt.noise_mm * Eigen::Vector2d(hash_uniform(opt.seed, ka * 16 + kp, i, j, k * 2),
                                               hash_uniform(opt.seed, ka * 16 + kp, i, j, k * 2 + 1)) /
                std::sqrt(2.0);
        }
        return tr.at(s, uv);
      });
      orient_outward(piece);
      append(mesh, piece);
    }
    mesh.name = ad.name;
    Articulator art;
    art.name = ad.name;
    art.role = ad.role;
    art.file = ad.name + ".ply";
    art.mesh = std::move(mesh);
    res.scene.articulators.push_back(std::move(art));
    report(0.05 + 0.35 * (ka + 1) / arts.size());
  }

  // ---- ground-truth tube
  const int gni = res.counts.cavity_stations, gnj = res.counts.cavity_columns;
  std::vector<double> ring_s;
  {
    std::vector<double> knots = {0.0};
    knots.insert(knots.end(), tr.af.s_mm.begin(), tr.af.s_mm.end());
    knots.push_back(L);
    if (res.counts.cavity_intervals.size() != knots.size() - 1)
      throw InputError("phantom: the given counts do not match the number of area-function sections");
    for (size_t k = 1; k < knots.size(); ++k) {
      const int m = res.counts.cavity_intervals[k - 1];
      for (int q = 0; q < m; ++q) ring_s.push_back(knots[k - 1] + (knots[k] - knots[k - 1]) * q / m);
    }
    ring_s.push_back(L);
  }
  auto gt_wall = [&](int i, int j) {
    const double s = ring_s[i];
    const Shape W = tr.wall(s);
    return tr.at(s, W.at(W.psi_of_t(kTwoPi * j / gnj)));
  };
  TriMesh tube = tube_surface(gni, gnj, gt_wall, [&](int i) { return tr.ml.point(ring_s[i]); });
  orient_outward(tube);
  TriMesh cavity = tube;
  res.tube_volume_exact_mm3 = tr.af.integral_mm3();
  report(0.45);

  // ---- side branches: pockets added to the cavity and cut out of the articulators
  const std::vector<PocketSpec> pockets = pocket_specs(tr, lay, opt.branches);
  if (!pockets.empty()) {
    TriMesh all_pockets;
    double added_total = 0;
    for (const auto& ps : pockets) {
      const int pni = std::max(8, static_cast<int>(std::ceil((ps.s1 - ps.s0) * rs / 0.5)));
      const int pnj = std::max(16, static_cast<int>(std::ceil(40 * rs)));
      TriMesh pm = tube_surface(
          pni, pnj,
          [&](int i, int j) {
            const double s = ps.s0 + (ps.s1 - ps.s0) * i / pni;
            // Half a column off the symmetry planes, where the other meshes have vertices (generic position).
            return tr.at(s, pocket_point(tr, ps, s, kTwoPi * (j + 0.5) / pnj));
          },
          [&](int i) {
            const double s = ps.s0 + (ps.s1 - ps.s0) * i / pni;
            return tr.at(s, pocket_centre(tr, ps, s));
          });
      orient_outward(pm);
      pm.name = ps.name;
      // What the pocket adds = pocket minus its part inside the tube; the tube piece over the pocket's range uses
      // the ground-truth rings, so the intersection is exactly the one in the full union.
      int i0 = 0, i1 = gni;
      while (i0 + 1 < gni && ring_s[i0 + 1] < ps.s0 - 1.0) ++i0;
      while (i1 - 1 > i0 && ring_s[i1 - 1] > ps.s1 + 1.0) --i1;
      TriMesh local = tube_surface(
          i1 - i0, gnj, [&](int i, int j) { return gt_wall(i0 + i, j); },
          [&](int i) { return tr.ml.point(ring_s[i0 + i]); });
      orient_outward(local);
      PhantomBranch br;
      br.name = ps.name;
      br.s_begin_mm = ps.s0;
      br.s_open_mm = ps.s_open;
      br.s_end_mm = ps.s1;
      br.pocket_volume_mm3 = detail::enclosed_volume(pm);
      const TriMesh inside = detail::mesh_boolean(pm, local, detail::BooleanOp::intersection, ps.name.c_str());
      br.added_volume_mm3 = br.pocket_volume_mm3 - detail::enclosed_volume(inside);
      added_total += br.added_volume_mm3;
      res.branches.push_back(br);
      append(all_pockets, pm);
    }
    report(0.55);
    cavity = detail::mesh_boolean(tube, all_pockets, detail::BooleanOp::union_, "the ground-truth cavity");
    report(0.65);
    Eigen::Vector3d pmin = all_pockets.V.colwise().minCoeff(), pmax = all_pockets.V.colwise().maxCoeff();
    for (size_t ka = 0; ka < res.scene.articulators.size(); ++ka) {
      Articulator& art = res.scene.articulators[ka];
      const Eigen::Vector3d amin = art.mesh.V.colwise().minCoeff(), amax = art.mesh.V.colwise().maxCoeff();
      if ((amin.array() > pmax.array()).any() || (amax.array() < pmin.array()).any()) continue;
      const std::string what = "articulator " + art.name + " minus the side branches";
      art.mesh = detail::mesh_boolean(art.mesh, all_pockets, detail::BooleanOp::difference, what.c_str());
      art.mesh.name = art.name;
      report(0.65 + 0.3 * (ka + 1) / res.scene.articulators.size());
    }
    res.cavity_volume_expected_mm3 = res.tube_volume_exact_mm3 + added_total;
  } else {
    res.cavity_volume_expected_mm3 = res.tube_volume_exact_mm3;
  }

  // ---- labels of the cavity: inlet/outlet caps, wall of the articulator that nominally covers the face
  {
    cavity.name = "ground_truth_cavity";
    cavity.labels.resize(cavity.num_faces());
    const std::vector<ArtDef> nominal = articulator_defs(tr, lay);
    for (int f = 0; f < cavity.num_faces(); ++f) {
      const Eigen::Vector3d c =
          (cavity.V.row(cavity.F(f, 0)) + cavity.V.row(cavity.F(f, 1)) + cavity.V.row(cavity.F(f, 2))).transpose() / 3.0;
      const Eigen::Vector3d suv = tr.ml.to_tube(c);
      const double s = suv.x();
      if (s < 1e-7 * L) {
        cavity.labels[f] = surface_label::inlet;
        continue;
      }
      if (s > L * (1 - 1e-7)) {
        cavity.labels[f] = surface_label::outlet;
        continue;
      }
      const double phi = wrap_positive(std::atan2(suv.z(), suv.y())) * 180.0 / kPi;
      int owner = 0;
      for (size_t k = 0; k < nominal.size(); ++k) {
        const ArtDef& a = nominal[k];
        if (s < a.s_lo || s > a.s_hi) continue;
        if (a.ring) {
          owner = static_cast<int>(k);
          break;
        }
        bool hit = false;
        for (const auto& pc : a.pieces) {
          const double rel = wrap_positive(deg2rad(phi - pc.phi_lo)) * 180.0 / kPi;
          hit |= rel <= pc.phi_hi - pc.phi_lo;
        }
        if (hit) {
          owner = static_cast<int>(k);
          break;
        }
      }
      cavity.labels[f] = surface_label::wall(owner);
    }
  }
  res.cavity = std::move(cavity);
  res.cavity_volume_mesh_mm3 = detail::enclosed_volume(res.cavity);

  // ---- stations: every mm, between mesh rings where possible
  for (double s = 0.5; s < L; s += 1.0) {
    PhantomStation st;
    st.s_mm = s;
    st.area_mm2 = tr.af.area_at(s);
    const Shape W = tr.wall(s);
    st.semi_u_mm = W.a;
    st.semi_v_mm = W.b;
    st.exponent = W.n;
    st.origin = tr.ml.point(s);
    st.normal = tr.ml.tangent(s);
    st.u = tr.ml.lateral();
    st.v = tr.ml.normal(s);
    for (const auto& b : res.branches) st.near_branch |= (s >= b.s_begin_mm - 2.0 && s <= b.s_end_mm + 2.0);
    res.stations.push_back(st);
  }

  // ---- landmarks and placement
  const Eigen::Matrix4d& M = opt.placement;
  const Eigen::Matrix3d Rm = M.topLeftCorner<3, 3>();
  for (auto& a : res.scene.articulators) transform_mesh(a.mesh, M);
  transform_mesh(res.cavity, M);
  for (auto& st : res.stations) {
    st.origin = xform_point(M, st.origin);
    st.normal = Rm * st.normal;
    st.u = Rm * st.u;
    st.v = Rm * st.v;
  }
  res.scene.landmarks.glottis = xform_point(M, tr.ml.point(0));
  res.scene.landmarks.lips = xform_point(M, tr.ml.point(L));
  const int nmid = static_cast<int>(std::ceil(L / 2.0));
  for (int i = 0; i <= nmid; ++i) res.scene.landmarks.midline.push_back(xform_point(M, tr.ml.point(L * i / nmid)));
  res.scene.reconstruction = nlohmann::json::object();
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report(1.0);
  return res;
}

void make_phantom_sequence(const PhantomOptions& options, const AreaFunction& from, const AreaFunction& to,
                           int frames, const std::function<void(int, const PhantomResult&)>& sink) {
  if (frames < 2 || frames > 10000) throw InputError("phantom: --frames must be in [2, 10000], found " + std::to_string(frames));
  PhantomOptions o = options;
  for (int k = 0; k < frames; ++k) {
    o.area_function = blend_area_functions(from, to, static_cast<double>(k) / (frames - 1));
    PhantomResult r = make_phantom(o);
    if (k == 0) o.counts = r.counts;
    sink(k, r);
  }
}

}  // namespace vtrecon
