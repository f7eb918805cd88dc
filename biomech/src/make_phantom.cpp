// make_phantom(): the phantom in named steps (validate, tract, layout, seams, counts, articulators, truth tube, side
// branches, defects, labels, stations, placement). The designed geometry is in phantom_geometry.hpp, the defects of
// real models in phantom_defects.cpp.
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
#include "phantom_defects.hpp"
#include "phantom_geometry.hpp"

namespace vtrecon {

using namespace phantom;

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

namespace {

// Everything the steps hand on to each other.
struct Build {
  Tract tr;
  Layout lay;
  std::vector<ArtDef> arts;
  PhantomResult res;
  std::vector<double> ring_s;  // s of the ground-truth tube's rings
  TriMesh tube, cavity;
};

bool finite_nonneg(double x) { return std::isfinite(x) && x >= 0; }

// Seam overrides as given, plus the wide slits of the gap defect.
std::vector<SeamSetting> seam_settings(const PhantomOptions& opt) {
  std::vector<SeamSetting> out = opt.seams;
  if (opt.defects.gap)
    for (size_t k = 0; k < opt.defects.gap_seams.size() && k < opt.defects.gap_widths_mm.size(); ++k)
      out.push_back({opt.defects.gap_seams[k], "gap", opt.defects.gap_widths_mm[k]});
  return out;
}

// True when `setting` (a full seam name or one without _left/_right) names a longitudinal seam only.
bool longitudinal_setting(const std::string& setting) {
  bool any = false, all = true;
  for (const auto& sd : seam_defs(Layout{})) {
    if (sd.name != setting && sd.name.rfind(setting + "_", 0) != 0) continue;
    any = true;
    all &= sd.longitudinal;
  }
  return any && all;
}

// ---- step 1: validate options
void validate_seam_options(const PhantomOptions& opt) {
  // Gaps and overlaps: the largest must leave tissue (thickness) and tube (checked at the seams below). A
  // longitudinal seam only shortens an articulator, which the articulator step checks.
  const double max_defect = std::max(opt.gap_mm, opt.overlap_mm);
  const std::vector<SeamSetting> seams = seam_settings(opt);
  for (const auto& s : seams) {
    if (s.kind != "gap" && s.kind != "overlap")
      throw InputError("phantom: seam " + s.seam + ": kind must be gap or overlap, found \"" + s.kind + "\"");
    if (!finite_nonneg(s.value_mm))
      throw InputError("phantom: seam " + s.seam + ": value must be >= 0 mm, found " + std::to_string(s.value_mm));
    bool known = false;
    for (const auto& [n, k] : phantom_seam_names()) known |= (n == s.seam || n.rfind(s.seam + "_", 0) == 0);
    if (!known) throw InputError("phantom: unknown seam \"" + s.seam + "\" (see `vtrecon phantom --list-seams`)");
  }
  double max_seam = max_defect;
  for (const auto& s : seams)
    if (!longitudinal_setting(s.seam)) max_seam = std::max(max_seam, s.value_mm);
  if (max_seam >= opt.tissue_mm / 2)
    throw InputError("phantom: a gap/overlap of " + std::to_string(max_seam) + " mm is wider than the tissue allows (< " +
                     std::to_string(opt.tissue_mm / 2) + " mm, half the tissue thickness)");
}

void validate_options(const PhantomOptions& opt) {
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
  validate_defect_options(opt);
  validate_seam_options(opt);
}

// ---- step 2: tract and midline (the bend radius grows until wall + tissue fit inside it)
Tract make_tract(const PhantomOptions& opt) {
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
  return tr;
}

// ---- step 3: layout (longitudinal seams)
Layout make_layout(const Tract& tr) {
  Layout lay;
  lay.s_lx = 20.0;
  lay.s_v0 = tr.ml.bend_begin() - 8.0;
  lay.s_v1 = tr.ml.bend_end() + 12.0;
  lay.s_lp = tr.L() - 12.0;
  return lay;
}

// ---- step 4: seams: the moving articulator's side is offset (+g retreat, -d advance)
void apply_seams(Build& b, const PhantomOptions& opt) {
  const std::vector<SeamDef> sdefs = seam_defs(b.lay);
  const std::vector<SeamSetting> settings = seam_settings(opt);
  for (const auto& sd : sdefs) {
    PhantomSeam ps;
    ps.name = sd.name;
    ps.kind = sd.kind;
    ps.value_mm = sd.kind == "gap" ? opt.gap_mm : opt.overlap_mm;
    for (const auto& s : settings)
      if (s.seam == sd.name || sd.name.rfind(s.seam + "_", 0) == 0) {
        ps.kind = s.kind;
        ps.value_mm = s.value_mm;
      }
    ps.fixed = find_art(b.arts, sd.fixed);
    ps.moving = find_art(b.arts, sd.moving);
    ps.longitudinal = sd.longitudinal;
    const double off = ps.kind == "gap" ? ps.value_mm : -ps.value_mm;
    ArtDef& mv = b.arts[ps.moving];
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
      ps.s_begin_mm = std::max(mv.s_lo, b.arts[ps.fixed].s_lo);
      ps.s_end_mm = std::min(mv.s_hi, b.arts[ps.fixed].s_hi);
    }
    b.res.seams.push_back(ps);
  }
}

// Knots of the ground-truth tube: 0, the section centres of the area function, L.
std::vector<double> tube_knots(const Tract& tr) {
  std::vector<double> knots = {0.0};
  knots.insert(knots.end(), tr.af.s_mm.begin(), tr.af.s_mm.end());
  knots.push_back(tr.L());
  return knots;
}

// ---- step 5: counts (fixed across a sequence)
PhantomCounts make_counts(const Build& b, const PhantomOptions& opt) {
  const double rs = opt.resolution;
  if (opt.counts) {
    if (opt.counts->stations.size() != b.arts.size() || opt.counts->columns.size() != b.arts.size())
      throw InputError("phantom: the given counts do not match the articulator layout");
    return *opt.counts;
  }
  PhantomCounts c;
  for (const auto& a : b.arts) {
    c.stations.push_back(std::max(2, static_cast<int>(std::ceil((a.s_hi - a.s_lo) * rs / a.h_s))));
    c.columns.push_back(std::max(4, static_cast<int>(std::ceil(a.cols * rs))));
  }
  // Rings sit on every section centre of the area function (its kinks), with uniform rings between.
  const std::vector<double> knots = tube_knots(b.tr);
  for (size_t k = 1; k < knots.size(); ++k)
    c.cavity_intervals.push_back(std::max(1, static_cast<int>(std::ceil((knots[k] - knots[k - 1]) * rs / 0.9))));
  c.cavity_stations = 0;
  for (int m : c.cavity_intervals) c.cavity_stations += m;
  c.cavity_columns = std::max(16, static_cast<int>(std::ceil(112 * rs)));
  return c;
}

// ---- step 6: articulators (plain lattice, or shaped by the defects)
TriMesh plain_piece(const Tract& tr, const ArtDef& ad, size_t ka, size_t kp, int ni, int nj, double s_lo, double s_hi,
                    const PhantomOptions& opt) {
  const Piece& pc = ad.pieces[kp];
  const int nk = ad.layers;
  // Per-station column points of wall and outer curve (computed once per station).
  std::vector<std::vector<Eigen::Vector2d>> wall_pts(ni + 1), outer_pts(ni + 1);
  for (int i = 0; i <= ni; ++i) {
    const double s = s_lo + (s_hi - s_lo) * i / ni;
    piece_columns(tr, ad, pc, s, nj, nullptr, wall_pts[i], outer_pts[i]);
  }
  TriMesh piece = lattice_surface(ni, nj, nk, ad.ring, [&](int i, int j, int k) {
    const double s = s_lo + (s_hi - s_lo) * i / ni;
    Eigen::Vector2d uv = wall_pts[i][j] + (static_cast<double>(k) / nk) * (outer_pts[i][j] - wall_pts[i][j]);
    add_noise(uv, opt, ka, kp, i, j, k);
    return tr.at(s, uv);
  });
  orient_outward(piece);
  return piece;
}

void build_articulators(Build& b, const PhantomOptions& opt, const std::function<void(double)>& report) {
  for (size_t ka = 0; ka < b.arts.size(); ++ka) {
    const ArtDef& ad = b.arts[ka];
    const double s_lo = ad.s_lo + ad.off_s_lo, s_hi = ad.s_hi - ad.off_s_hi;
    if (!(s_hi - s_lo > 2.0)) throw InputError("phantom: the gaps/overlaps leave articulator " + ad.name + " no length");
    const int ni = b.res.counts.stations[ka], nj = b.res.counts.columns[ka];
    const Shaping shaping = articulator_shaping(b.tr, b.lay, ad, ni, nj, opt);
    TriMesh mesh;
    for (size_t kp = 0; kp < ad.pieces.size(); ++kp) {
      if (shaping.plain()) append(mesh, plain_piece(b.tr, ad, ka, kp, ni, nj, s_lo, s_hi, opt));
      else append(mesh, shaped_piece(b.tr, ad, ka, kp, ni, nj, shaping, opt, b.res.defects));
    }
    mesh.name = ad.name;
    Articulator art;
    art.name = ad.name;
    art.role = ad.role;
    art.file = ad.name + ".ply";
    art.mesh = std::move(mesh);
    b.res.scene.articulators.push_back(std::move(art));
    report(0.05 + 0.35 * (ka + 1) / b.arts.size());
  }
}

// ---- step 7: ground-truth tube
Eigen::Vector3d truth_wall_point(const Build& b, int i, int j) {
  const double s = b.ring_s[i];
  const Shape W = b.tr.wall(s);
  return b.tr.at(s, W.at(W.psi_of_t(kTwoPi * j / b.res.counts.cavity_columns)));
}

void build_truth_tube(Build& b) {
  const int gni = b.res.counts.cavity_stations, gnj = b.res.counts.cavity_columns;
  const std::vector<double> knots = tube_knots(b.tr);
  if (b.res.counts.cavity_intervals.size() != knots.size() - 1)
    throw InputError("phantom: the given counts do not match the number of area-function sections");
  for (size_t k = 1; k < knots.size(); ++k) {
    const int m = b.res.counts.cavity_intervals[k - 1];
    for (int q = 0; q < m; ++q) b.ring_s.push_back(knots[k - 1] + (knots[k] - knots[k - 1]) * q / m);
  }
  b.ring_s.push_back(b.tr.L());
  b.tube = tube_surface(
      gni, gnj, [&](int i, int j) { return truth_wall_point(b, i, j); },
      [&](int i) { return b.tr.ml.point(b.ring_s[i]); });
  orient_outward(b.tube);
  b.cavity = b.tube;
  b.res.tube_volume_exact_mm3 = b.tr.af.integral_mm3();
}

}  // namespace

// The tube between the truth rings that bracket [s0 - 1, s1 + 1], closed: the part of the truth that a pocket over
// [s0, s1] can overlap (same rings, so an intersection with it equals the one with the whole tube).
TriMesh phantom::local_truth_tube(const Tract& tr, const std::vector<double>& ring_s, int gnj, double s0, double s1) {
  const int gni = static_cast<int>(ring_s.size()) - 1;
  int i0 = 0, i1 = gni;
  while (i0 + 1 < gni && ring_s[i0 + 1] < s0 - 1.0) ++i0;
  while (i1 - 1 > i0 && ring_s[i1 - 1] > s1 + 1.0) --i1;
  auto wall = [&](int i, int j) {
    const double s = ring_s[i0 + i];
    const Shape W = tr.wall(s);
    return tr.at(s, W.at(W.psi_of_t(kTwoPi * j / gnj)));
  };
  TriMesh local = tube_surface(i1 - i0, gnj, wall, [&](int i) { return tr.ml.point(ring_s[i0 + i]); });
  orient_outward(local);
  return local;
}

namespace {

// ---- step 8: side branches: pockets added to the cavity and cut out of the articulators
TriMesh pocket_mesh(const Tract& tr, const PocketSpec& ps, double rs) {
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
  return pm;
}

void add_side_branches(Build& b, const PhantomOptions& opt, const std::function<void(double)>& report) {
  const std::vector<PocketSpec> pockets = pocket_specs(b.tr, b.lay, opt.branches);
  if (pockets.empty()) {
    b.res.cavity_volume_expected_mm3 = b.res.tube_volume_exact_mm3;
    return;
  }
  TriMesh all_pockets;
  double added_total = 0;
  for (const auto& ps : pockets) {
    const TriMesh pm = pocket_mesh(b.tr, ps, opt.resolution);
    // What the pocket adds = pocket minus its part inside the tube; the tube piece over the pocket's range uses
    // the ground-truth rings, so the intersection is exactly the one in the full union.
    const TriMesh local = local_truth_tube(b.tr, b.ring_s, b.res.counts.cavity_columns, ps.s0, ps.s1);
    PhantomBranch br;
    br.name = ps.name;
    br.s_begin_mm = ps.s0;
    br.s_open_mm = ps.s_open;
    br.s_end_mm = ps.s1;
    br.pocket_volume_mm3 = signed_volume(pm);
    const TriMesh inside = detail::mesh_boolean(pm, local, detail::BooleanOp::intersection, ps.name.c_str());
    br.added_volume_mm3 = br.pocket_volume_mm3 - signed_volume(inside);
    added_total += br.added_volume_mm3;
    b.res.branches.push_back(br);
    append(all_pockets, pm);
  }
  report(0.55);
  b.cavity = detail::mesh_boolean(b.tube, all_pockets, detail::BooleanOp::union_, "the ground-truth cavity");
  report(0.65);
  cut_from_articulators(b.res.scene, all_pockets, "the side branches", opt, report);
  b.res.cavity_volume_expected_mm3 = b.res.tube_volume_exact_mm3 + added_total;
}

// ---- step 10: labels of the cavity: inlet/outlet caps, wall of the articulator that nominally covers the face
int nominal_owner(const std::vector<ArtDef>& nominal, double s, double phi) {
  for (size_t k = 0; k < nominal.size(); ++k) {
    const ArtDef& a = nominal[k];
    if (s < a.s_lo || s > a.s_hi) continue;
    if (a.ring) return static_cast<int>(k);
    bool hit = false;
    for (const auto& pc : a.pieces) {
      const double rel = wrap_positive(deg2rad(phi - pc.phi_lo)) * 180.0 / kPi;
      hit |= rel <= pc.phi_hi - pc.phi_lo;
    }
    if (hit) return static_cast<int>(k);
  }
  return 0;
}

void label_cavity(Build& b) {
  TriMesh& cavity = b.cavity;
  const double L = b.tr.L();
  cavity.name = "ground_truth_cavity";
  cavity.labels.resize(cavity.num_faces());
  const std::vector<ArtDef> nominal = articulator_defs(b.tr, b.lay);
  for (int f = 0; f < cavity.num_faces(); ++f) {
    const Eigen::Vector3d c =
        (cavity.V.row(cavity.F(f, 0)) + cavity.V.row(cavity.F(f, 1)) + cavity.V.row(cavity.F(f, 2))).transpose() / 3.0;
    const Eigen::Vector3d suv = b.tr.ml.to_tube(c);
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
    cavity.labels[f] = surface_label::wall(nominal_owner(nominal, s, phi));
  }
  b.res.cavity = std::move(cavity);
  b.res.cavity_volume_mesh_mm3 = signed_volume(b.res.cavity);
}

// ---- step 11: stations: every mm, between mesh rings where possible
void make_stations(Build& b) {
  for (double s = 0.5; s < b.tr.L(); s += 1.0) {
    PhantomStation st;
    st.s_mm = s;
    st.area_mm2 = b.tr.af.area_at(s);
    const Shape W = b.tr.wall(s);
    st.semi_u_mm = W.a;
    st.semi_v_mm = W.b;
    st.exponent = W.n;
    st.origin = b.tr.ml.point(s);
    st.normal = b.tr.ml.tangent(s);
    st.u = b.tr.ml.lateral();
    st.v = b.tr.ml.normal(s);
    for (const auto& br : b.res.branches) st.near_branch |= (s >= br.s_begin_mm - 2.0 && s <= br.s_end_mm + 2.0);
    b.res.stations.push_back(st);
  }
}

// ---- step 12: landmarks and placement
void place_phantom(Build& b, const PhantomOptions& opt) {
  const double L = b.tr.L();
  const Eigen::Matrix4d& M = opt.placement;
  const Eigen::Matrix3d Rm = M.topLeftCorner<3, 3>();
  for (auto& a : b.res.scene.articulators) transform_mesh(a.mesh, M);
  transform_mesh(b.res.cavity, M);
  for (auto& st : b.res.stations) {
    st.origin = xform_point(M, st.origin);
    st.normal = Rm * st.normal;
    st.u = Rm * st.u;
    st.v = Rm * st.v;
  }
  b.res.scene.landmarks.glottis = xform_point(M, b.tr.ml.point(0));
  b.res.scene.landmarks.lips = xform_point(M, b.tr.ml.point(L));
  const int nmid = static_cast<int>(std::ceil(L / 2.0));
  for (int i = 0; i <= nmid; ++i) b.res.scene.landmarks.midline.push_back(xform_point(M, b.tr.ml.point(L * i / nmid)));
  b.res.scene.reconstruction = nlohmann::json::object();
}

}  // namespace

PhantomResult make_phantom(const PhantomOptions& opt, const std::function<void(double)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::function<void(double)> report = [&](double f) {
    if (progress) progress(f);
  };
  validate_options(opt);
  Build b;
  b.tr = make_tract(opt);
  b.lay = make_layout(b.tr);
  b.arts = articulator_defs(b.tr, b.lay);
  b.res.midline = b.tr.ml;
  b.res.tissue_mm = b.tr.tissue;
  b.res.area_function = b.tr.af;
  b.res.placement = opt.placement;
  apply_seams(b, opt);
  b.res.counts = make_counts(b, opt);
  report(0.05);
  build_articulators(b, opt, report);
  build_truth_tube(b);
  report(0.45);
  add_side_branches(b, opt, report);
  apply_mesh_defects(b.tr, b.lay, b.ring_s, b.res, opt, report);  // step 9: vestibule, fins
  label_cavity(b);
  make_stations(b);
  place_phantom(b, opt);
  b.res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report(1.0);
  return std::move(b.res);
}

void make_phantom_sequence(const PhantomOptions& options, const AreaFunctionMm& from, const AreaFunctionMm& to,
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
