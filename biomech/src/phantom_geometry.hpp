#pragma once
// Internal to biomech/: the designed geometry of the phantom (superellipse sections, tract, layout of the
// articulators and seams, side-branch pockets) and the structured mesh builders, shared by make_phantom.cpp and
// phantom_defects.cpp. Not installed; nothing here is part of the public API.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <vtrecon/biomech/area_function_mm.hpp>
#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/scene.hpp>
#include <vtrecon/mesh/signed_volume.hpp>
#include <vtrecon/mesh/trimesh.hpp>

#include "phantom_boolean.hpp"

namespace vtrecon::phantom {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kBend = kPi / 2.0;  // bend angle

inline double deg2rad(double d) { return d * kPi / 180.0; }
inline double wrap_positive(double a) {  // into [0, 2 pi)
  a = std::fmod(a, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}
inline double smoothstep(double x, double e0, double e1) {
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

inline double superellipse_k(double n) {  // area = k(n) * a * b
  const double g1 = std::tgamma(1.0 + 1.0 / n), g2 = std::tgamma(1.0 + 2.0 / n);
  return 4.0 * g1 * g1 / g2;
}

// The designed tract: midline, wall and tissue shapes as functions of s.
struct Tract {
  AreaFunctionMm af;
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

inline bool same_angle(double a, double b) { return std::abs(std::remainder(a - b, 360.0)) < 1e-9; }

inline std::vector<SeamDef> seam_defs(const Layout& lay) {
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

inline std::vector<ArtDef> articulator_defs(const Tract& tr, const Layout& lay) {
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

inline int find_art(const std::vector<ArtDef>& arts, const std::string& name) {
  for (size_t k = 0; k < arts.size(); ++k)
    if (arts[k].name == name) return static_cast<int>(k);
  return -1;
}

// Polar angle on `sh` where the line parallel to the ray at phi, shifted by delta towards side sigma (+1: the
// side of larger angles), meets the curve.
inline double seam_line_angle(const Shape& sh, double phi, double delta, int sigma, const std::string& seam) {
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

// The vertices and faces of a lattice surface being built: lattice point (i, j, k) (j periodic over nj columns when
// `periodic`) gets a vertex, at pos(i, j, k), the first time a face uses it; quads become two triangles.
class LatticeMesh {
 public:
  LatticeMesh(int ni, int nj, int nk, bool periodic, const std::function<Eigen::Vector3d(int, int, int)>& pos)
      : nj_(nj), nk_(nk), nJ_(periodic ? nj : nj + 1), periodic_(periodic), pos_(pos),
        index_(static_cast<size_t>(ni + 1) * nJ_ * (nk + 1), -1) {}
  int vid(int i, int j, int k) {
    if (periodic_) j = ((j % nj_) + nj_) % nj_;
    int& slot = index_[(static_cast<size_t>(i) * nJ_ + j) * (nk_ + 1) + k];
    if (slot < 0) {
      slot = static_cast<int>(verts_.size());
      verts_.push_back(pos_(i, j, k));
    }
    return slot;
  }
  // Quad (a, b, c, d) counter-clockwise about the normal `flip ? -n : n`.
  void quad(int a, int b, int c, int d, bool flip) {
    if (flip) std::swap(b, d);
    faces_.emplace_back(a, b, c);
    faces_.emplace_back(a, c, d);
  }
  TriMesh mesh() const {
    TriMesh m;
    m.V.resize(static_cast<int>(verts_.size()), 3);
    for (size_t v = 0; v < verts_.size(); ++v) m.V.row(static_cast<int>(v)) = verts_[v].transpose();
    m.F.resize(static_cast<int>(faces_.size()), 3);
    for (size_t f = 0; f < faces_.size(); ++f) m.F.row(static_cast<int>(f)) = faces_[f].transpose();
    return m;
  }

 private:
  int nj_, nk_, nJ_;
  bool periodic_;
  const std::function<Eigen::Vector3d(int, int, int)>& pos_;
  std::vector<int> index_;
  std::vector<Eigen::Vector3d> verts_;
  std::vector<Eigen::Vector3i> faces_;
};

// Surface of a structured solid lattice (i in [0, ni], j in [0, nj] or periodic over nj columns, k in [0, nk]);
// pos(i, j, k) is called once per boundary lattice point. Faces come out consistently oriented; the caller fixes
// the global sign.
inline TriMesh lattice_surface(int ni, int nj, int nk, bool periodic,
                        const std::function<Eigen::Vector3d(int, int, int)>& pos) {
  LatticeMesh lm(ni, nj, nk, periodic, pos);
  auto vid = [&](int i, int j, int k) { return lm.vid(i, j, k); };
  auto quad = [&](int a, int b, int c, int d, bool flip) { lm.quad(a, b, c, d, flip); };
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
  return lm.mesh();
}

// Lattice surface of a subset of the cells: the boundary faces of the cells for which present(i, j, k) holds
// (cell (i, j, k) spans lattice points i..i+1, j..j+1, k..k+1), with the same orientation convention as
// lattice_surface. wall(i, j) false leaves the k = 0 face of cell (i, j, 0) out (a hole in the wall); wall_only keeps
// only the k = 0 faces (an open sheet). Used by the defects only: the plain phantom uses lattice_surface.
inline TriMesh lattice_surface_masked(int ni, int nj, int nk, bool periodic,
                                      const std::function<bool(int, int, int)>& present,
                                      const std::function<bool(int, int)>& wall, bool wall_only,
                                      const std::function<Eigen::Vector3d(int, int, int)>& pos) {
  LatticeMesh lm(ni, nj, nk, periodic, pos);
  auto vid = [&](int i, int j, int k) { return lm.vid(i, j, k); };
  auto quad = [&](int a, int b, int c, int d, bool flip) { lm.quad(a, b, c, d, flip); };
  auto has = [&](int i, int j, int k) {
    if (i < 0 || i >= ni || k < 0 || k >= nk) return false;
    if (periodic) j = ((j % nj) + nj) % nj;
    else if (j < 0 || j >= nj) return false;
    return present(i, j, k);
  };
  for (int i = 0; i < ni; ++i)
    for (int j = 0; j < nj; ++j)
      for (int k = 0; k < nk; ++k) {
        if (!present(i, j, k)) continue;
        const bool bottom = k == 0 ? wall(i, j) : !has(i, j, k - 1);
        if (bottom && (!wall_only || k == 0))
          quad(vid(i, j, k), vid(i + 1, j, k), vid(i + 1, j + 1, k), vid(i, j + 1, k), true);
        if (wall_only) continue;
        if (!has(i, j, k + 1))
          quad(vid(i, j, k + 1), vid(i + 1, j, k + 1), vid(i + 1, j + 1, k + 1), vid(i, j + 1, k + 1), false);
        if (!has(i - 1, j, k)) quad(vid(i, j, k), vid(i, j + 1, k), vid(i, j + 1, k + 1), vid(i, j, k + 1), true);
        if (!has(i + 1, j, k))
          quad(vid(i + 1, j, k), vid(i + 1, j + 1, k), vid(i + 1, j + 1, k + 1), vid(i + 1, j, k + 1), false);
        if (!has(i, j - 1, k)) quad(vid(i, j, k), vid(i, j, k + 1), vid(i + 1, j, k + 1), vid(i + 1, j, k), true);
        if (!has(i, j + 1, k))
          quad(vid(i, j + 1, k), vid(i, j + 1, k + 1), vid(i + 1, j + 1, k + 1), vid(i + 1, j + 1, k), false);
      }
  return lm.mesh();
}

// Closed tube: rings wall(i, j) (j periodic over nj), caps fanned about centre(i) at i = 0 and i = ni.
inline TriMesh tube_surface(int ni, int nj, const std::function<Eigen::Vector3d(int, int)>& wall,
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

inline void orient_outward(TriMesh& m) {
  if (signed_volume(m) < 0) m.F.col(1).swap(m.F.col(2));
}

inline void append(TriMesh& dst, const TriMesh& src) {
  const int nv = dst.num_vertices(), nf = dst.num_faces();
  dst.V.conservativeResize(nv + src.num_vertices(), 3);
  dst.V.bottomRows(src.num_vertices()) = src.V;
  dst.F.conservativeResize(nf + src.num_faces(), 3);
  dst.F.bottomRows(src.num_faces()) = src.F.array() + nv;
}

inline void transform_mesh(TriMesh& m, const Eigen::Matrix4d& M) {
  for (int i = 0; i < m.V.rows(); ++i) {
    const Eigen::Vector3d p = m.V.row(i).transpose();
    m.V.row(i) = (M.topLeftCorner<3, 3>() * p + M.topRightCorner<3, 1>()).transpose();
  }
}

inline Eigen::Vector3d xform_point(const Eigen::Matrix4d& M, const Eigen::Vector3d& p) {
  return M.topLeftCorner<3, 3>() * p + M.topRightCorner<3, 1>();
}

inline uint64_t mix(uint64_t x) {  // splitmix64
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
inline double hash_uniform(uint64_t seed, uint64_t a, uint64_t b, uint64_t c, uint64_t d) {  // in [-1, 1)
  const uint64_t h = mix(mix(mix(mix(mix(seed) ^ a) ^ b) ^ c) ^ d);
  return (h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

struct PocketSpec {
  std::string name, family;
  int axis;  // 0: +u, 1: -u, 2: +v
  double s0, s_open, s1, half_across, wall, depth, penetrate;
};

inline std::vector<PocketSpec> pocket_specs(const Tract& tr, const Layout& lay, const std::vector<std::string>& branches) {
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
inline Eigen::Vector2d pocket_point(const Tract& tr, const PocketSpec& p, double s, double t) {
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

inline Eigen::Vector2d pocket_centre(const Tract& tr, const PocketSpec& p, double s) {
  const Eigen::Vector2d a = pocket_point(tr, p, s, 0.0), b = pocket_point(tr, p, s, kPi);
  return 0.5 * (a + b);
}

// A window in the columns of one piece: columns split into three runs, the middle run spanning the wall arc of
// `half_width_mm` either side of the polar angle `centre_rad` (unwrapped into the piece's range).
struct ColumnSplit {
  double centre_rad = 0, half_width_mm = 0;
  int counts[3] = {0, 0, 0};  // columns before, in and after the window (sum = nj)
};

// Arc length along the superellipse between polar angles p0 < p1 (polyline of 0.0005 rad steps).
inline double wall_arc_mm(const Shape& W, double p0, double p1) {
  const int n = std::max(1, static_cast<int>(std::ceil((p1 - p0) / 0.0005)));
  double len = 0;
  Eigen::Vector2d prev = W.at(p0);
  for (int q = 1; q <= n; ++q) {
    const Eigen::Vector2d cur = W.at(p0 + (p1 - p0) * q / n);
    len += (cur - prev).norm();
    prev = cur;
  }
  return len;
}

// Polar angle at arc length `arc` from `from` along the superellipse, in direction dir (+1 / -1).
inline double angle_at_arc(const Shape& W, double from, double arc, int dir) {
  const double step = 0.0005;
  double len = 0, a = from;
  Eigen::Vector2d prev = W.at(a);
  for (int q = 0; q < 20000; ++q) {
    const Eigen::Vector2d cur = W.at(a + dir * step);
    const double d = (cur - prev).norm();
    if (len + d >= arc) return a + dir * step * (arc - len) / d;
    len += d;
    a += dir * step;
    prev = cur;
  }
  return a;
}

// Wall and outer points of every column of one piece of an articulator at s. Ring: nj periodic columns, uniform in
// the eccentric angle; piece: nj + 1 columns between its two seam lines (offset by the gaps/overlaps), uniform in
// the eccentric angle, or in three runs when `split` places a window.
inline void piece_columns(const Tract& tr, const ArtDef& ad, const Piece& pc, double s, int nj, const ColumnSplit* split,
                          std::vector<Eigen::Vector2d>& wall, std::vector<Eigen::Vector2d>& outer) {
  const Shape W = tr.wall(s), O = tr.outer(s);
  wall.resize(nj + 1);
  outer.resize(nj + 1);
  if (ad.ring) {
    for (int j = 0; j < nj; ++j) {
      const double psi = W.psi_of_t(kTwoPi * j / nj);
      wall[j] = W.at(psi);
      outer[j] = O.at(psi);
    }
    return;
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
  auto put = [&](int j, double psi) {
    const double f = (psi - w_lo) / (w_hi - w_lo);
    wall[j] = W.at(psi);
    outer[j] = O.at(o_lo + f * (o_hi - o_lo));
  };
  if (!split) {
    const double t_lo = W.t_of_psi(w_lo);
    const double t_span = wrap_positive(W.t_of_psi(w_hi) - t_lo);
    for (int j = 0; j <= nj; ++j) {
      double psi = j == 0 ? w_lo : j == nj ? w_hi : w_lo + wrap_positive(W.psi_of_t(t_lo + t_span * j / nj) - w_lo);
      put(j, psi);
    }
    return;
  }
  const double c = w_lo + wrap_positive(split->centre_rad - w_lo);
  const double a = angle_at_arc(W, c, split->half_width_mm, -1), b = angle_at_arc(W, c, split->half_width_mm, +1);
  if (!(a > w_lo + deg2rad(3.0) && b < w_hi - deg2rad(3.0)))
    throw InputError("phantom: the wall patch (" + std::to_string(2 * split->half_width_mm) + " mm wide) does not fit in " +
                     "the wall of articulator " + ad.name + " at s = " + std::to_string(s) + " mm (its wall arc is " +
                     std::to_string(wall_arc_mm(W, w_lo, w_hi)) + " mm); choose a smaller width or a wider tract");
  const double bounds[4] = {w_lo, a, b, w_hi};
  int j = 0;
  for (int r = 0; r < 3; ++r) {
    const int m = split->counts[r];
    const double t0 = W.t_of_psi(bounds[r]), span = wrap_positive(W.t_of_psi(bounds[r + 1]) - t0);
    for (int q = 0; q < m; ++q, ++j)
      put(j, q == 0 ? bounds[r] : bounds[r] + wrap_positive(W.psi_of_t(t0 + span * q / m) - bounds[r]));
  }
  put(nj, w_hi);
}

inline void add_noise(Eigen::Vector2d& uv, const PhantomOptions& opt, size_t ka, size_t kp, int i, int j, int k) {
  if (opt.noise_mm > 0 && k > 0) {
    uv += opt.noise_mm * Eigen::Vector2d(hash_uniform(opt.seed, ka * 16 + kp, i, j, k * 2),
                                         hash_uniform(opt.seed, ka * 16 + kp, i, j, k * 2 + 1)) /
          std::sqrt(2.0);
  }
}

}  // namespace vtrecon::phantom
