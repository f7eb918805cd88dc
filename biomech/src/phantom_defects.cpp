// Defects of real head models for the phantom (issue 15): a window in the pharynx wall, wide gaps, a tilted seam,
// a vestibule behind a slit, an open sheet, a hole with non-manifold fins. Each changes articulators only.
#include "phantom_defects.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <map>
#include <set>

#include <vtrecon/error.hpp>

namespace vtrecon::phantom {

namespace {

}  // namespace

std::pair<double, double> wall_patch_range(const Layout& lay, const PhantomDefects& d) {
  const double sc = d.wall_patch_s_mm > 0 ? d.wall_patch_s_mm : lay.s_v0;
  return {sc - 0.5 * d.wall_patch_length_mm, sc + 0.5 * d.wall_patch_length_mm};
}

namespace {

const std::vector<std::string>& articulator_names() {
  static const std::vector<std::string> names = {"larynx", "pharynx", "velum", "tongue", "hard_palate", "mandible", "lips"};
  return names;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("phantom: " + what);
}

bool has_branch(const PhantomOptions& opt, const std::string& b) {
  return std::find(opt.branches.begin(), opt.branches.end(), b) != opt.branches.end();
}

void validate_named_articulator(const std::string& name, const char* option) {
  if (name.empty()) return;
  const auto& names = articulator_names();
  require(std::find(names.begin(), names.end(), name) != names.end(),
          std::string(option) + ": unknown articulator \"" + name +
              "\"; expected larynx, pharynx, velum, tongue, hard_palate, mandible or lips");
}

}  // namespace

void validate_defect_options(const PhantomOptions& opt) {
  const PhantomDefects& d = opt.defects;
  auto finite_in = [](double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; };
  if (d.wall_patch) {
    require(finite_in(d.wall_patch_length_mm, 2.0, 200.0),
            "wall patch length must be in [2, 200] mm, found " + std::to_string(d.wall_patch_length_mm));
    require(finite_in(d.wall_patch_width_mm, 1.0, 100.0),
            "wall patch width must be in [1, 100] mm, found " + std::to_string(d.wall_patch_width_mm));
    require(finite_in(d.wall_patch_s_mm, 0.0, 1e4), "wall patch centre s must be >= 0 mm (0 = automatic)");
    require(std::isfinite(d.wall_patch_angle_deg), "wall patch angle must be finite");
    require(!d.seam, "the wall_patch and seam defects both reshape the pharynx; make one phantom for each");
    require(d.open_sheet.empty() || (d.open_sheet != "pharynx" && d.open_sheet != "velum"),
            "the wall_patch defect cuts the pharynx and velum; give another articulator as the open sheet");
  }
  if (d.gap) {
    require(d.gap_widths_mm.size() == d.gap_seams.size() && !d.gap_seams.empty(),
            "gap defect: give one width per seam (found " + std::to_string(d.gap_widths_mm.size()) + " widths for " +
                std::to_string(d.gap_seams.size()) + " seams)");
    for (double g : d.gap_widths_mm)
      require(std::isfinite(g) && g > 0, "gap defect: widths must be > 0 mm, found " + std::to_string(g));
  }
  if (d.seam) {
    require(finite_in(d.seam_angle_deg, 5.0, 45.0),
            "seam angle must be in [5, 45] degrees, found " + std::to_string(d.seam_angle_deg));
    require(!has_branch(opt, "piriform") && !has_branch(opt, "vallecula"),
            "the seam defect tilts the larynx seam, where the piriform and vallecula branches lie; leave them out");
  }
  if (d.vestibule) {
    require(finite_in(d.vestibule_slit_mm, 0.1, 10.0), "vestibule slit must be in [0.1, 10] mm");
    require(finite_in(d.vestibule_height_mm, d.vestibule_slit_mm + 1.0, 30.0),
            "vestibule height must exceed the slit by >= 1 mm (and be <= 30 mm)");
    require(finite_in(d.vestibule_wall_mm, 0.5, 10.0), "vestibule wall must be in [0.5, 10] mm");
    require(finite_in(d.vestibule_depth_mm, 1.0, 20.0), "vestibule depth must be in [1, 20] mm");
    require(d.vestibule_wall_mm + d.vestibule_depth_mm <= opt.tissue_mm - 2.0,
            "vestibule wall + depth must leave >= 2 mm of the " + std::to_string(opt.tissue_mm) + " mm tissue");
    require(finite_in(d.vestibule_length_mm, 4.0, 40.0), "vestibule length must be in [4, 40] mm");
    require(!has_branch(opt, "interdental"), "the vestibule lies where the interdental branches are; leave them out");
  }
  validate_named_articulator(d.open_sheet, "open sheet");
  validate_named_articulator(d.nonmanifold, "nonmanifold");
  if (!d.nonmanifold.empty()) {
    require(finite_in(d.hole_mm, 0.5, 20.0), "hole size must be in [0.5, 20] mm, found " + std::to_string(d.hole_mm));
    require(d.fins >= 0 && d.fins <= 1000, "fins must be in [0, 1000], found " + std::to_string(d.fins));
  }
}

namespace {

// Station runs around the part of the wall patch on this articulator, and the column split at its middle.
void shape_window(const Tract& tr, const Layout& lay, const ArtDef& ad, int ni, int nj, const PhantomDefects& d,
                  Shaping& sh) {
  const double s_lo = sh.s_breaks.front(), s_hi = sh.s_breaks.back();
  const auto [sa, sb] = wall_patch_range(lay, d);
  const double wa = std::max(sa, s_lo), wb = std::min(sb, s_hi);
  if (!(wb - wa > 1e-9)) return;  // the patch is elsewhere
  if (ad.name == "pharynx")
    require(sa > s_lo + 2.0, "the wall patch begins at s = " + std::to_string(sa) + " mm, below the pharynx (" +
                                 std::to_string(s_lo) + " mm + 2 mm margin)");
  if (ad.name == "velum")
    require(sb < s_hi - 2.0, "the wall patch ends at s = " + std::to_string(sb) + " mm, beyond the velum (" +
                                 std::to_string(s_hi) + " mm - 2 mm margin)");
  std::vector<double> breaks = {s_lo};
  if (wa > s_lo + 1e-9) breaks.push_back(wa);
  const int window_run = static_cast<int>(breaks.size()) - 1;
  if (wb < s_hi - 1e-9) breaks.push_back(wb);
  breaks.push_back(s_hi);
  std::vector<int> counts;
  int used = 0;
  for (size_t r = 0; r + 1 < breaks.size(); ++r) {
    const int c = r + 2 == breaks.size() ? ni - used
                                         : std::max(1, static_cast<int>(std::lround(ni * (breaks[r + 1] - breaks[r]) / (s_hi - s_lo))));
    require(c >= 1, "the wall patch leaves articulator " + ad.name + " no stations beside it");
    counts.push_back(c);
    used += c;
  }
  sh.s_breaks = breaks;
  sh.s_counts = counts;
  sh.win_i0 = 0;
  for (int r = 0; r < window_run; ++r) sh.win_i0 += counts[r];
  sh.win_i1 = sh.win_i0 + counts[window_run];
  sh.window_piece = 0;
  sh.split.centre_rad = deg2rad(d.wall_patch_angle_deg);
  sh.split.half_width_mm = 0.5 * d.wall_patch_width_mm;
  // Columns per run in proportion to the eccentric-angle spans at the middle of the window's part.
  const double sc = 0.5 * (wa + wb);
  const Piece& pc = ad.pieces[0];
  const Shape W = tr.wall(sc);
  const double w_lo = seam_line_angle(W, deg2rad(pc.phi_lo), pc.off_lo, +1, ad.name);
  const double w_hi = seam_line_angle(W, deg2rad(pc.phi_hi), pc.off_hi, -1, ad.name);
  const double c = w_lo + wrap_positive(sh.split.centre_rad - w_lo);
  const double a = angle_at_arc(W, c, sh.split.half_width_mm, -1), b = angle_at_arc(W, c, sh.split.half_width_mm, +1);
  require(a > w_lo && b < w_hi, "the wall patch (" + std::to_string(d.wall_patch_width_mm) +
                                    " mm wide) does not fit in the wall of articulator " + ad.name + " at s = " +
                                    std::to_string(sc) + " mm (its arc is " + std::to_string(wall_arc_mm(W, w_lo, w_hi)) +
                                    " mm); use a narrower patch or a wider pharynx (e.g. --vowel i)");
  const double bounds[4] = {w_lo, a, b, w_hi};
  double span[3], total = 0;
  for (int r = 0; r < 3; ++r) total += span[r] = wrap_positive(W.t_of_psi(bounds[r + 1]) - W.t_of_psi(bounds[r]));
  sh.split.counts[0] = std::max(1, static_cast<int>(std::lround(nj * span[0] / total)));
  sh.split.counts[1] = std::max(2, static_cast<int>(std::lround(nj * span[1] / total)));
  sh.split.counts[2] = nj - sh.split.counts[0] - sh.split.counts[1];
  require(sh.split.counts[2] >= 1, "the wall patch leaves articulator " + ad.name + " no columns beside it");
}

// The larynx seam as the plane s = s_lx + u tan(angle); the gap/overlap offset stays perpendicular to it.
void shape_tilt(const Tract& tr, const Layout& lay, const ArtDef& ad, const PhantomDefects& d, Shaping& sh) {
  const double th = deg2rad(d.seam_angle_deg), t = std::tan(th);
  const double reach = tr.outer(lay.s_lx).a * t;  // half the s-extent of the tilted seam
  require(lay.s_lx + reach + 2.0 < tr.ml.pharynx_mm && lay.s_lx - reach > 2.0,
          "a seam tilted by " + std::to_string(d.seam_angle_deg) + " degrees reaches s = " +
              std::to_string(lay.s_lx - reach) + ".." + std::to_string(lay.s_lx + reach) +
              " mm, beyond the straight pharynx; use a smaller angle");
  if (std::abs(ad.s_hi - lay.s_lx) < 1e-9) {
    sh.tan_hi = t;
    sh.s_breaks.back() = ad.s_hi - ad.off_s_hi / std::cos(th);
  }
  if (std::abs(ad.s_lo - lay.s_lx) < 1e-9) {
    sh.tan_lo = t;
    sh.s_breaks.front() = ad.s_lo + ad.off_s_lo / std::cos(th);
  }
  require(sh.s_breaks.back() - sh.s_breaks.front() > 2.0 * reach + 2.0,
          "the tilted seam leaves articulator " + ad.name + " too short");
  // Only a run next to the tilted end follows the seam (its stations move with u); the rest stays plain.
  const double total = sh.s_breaks.back() - sh.s_breaks.front(), run = 2.0 * reach + 3.0;
  if (total - run < 3.0) return;
  const int ni = sh.s_counts.front();
  const int c = std::clamp(static_cast<int>(std::lround(ni * run / total)), 1, ni - 1);
  if (sh.tan_lo != 0) {
    sh.s_breaks.insert(sh.s_breaks.begin() + 1, sh.s_breaks.front() + run);
    sh.s_counts = {c, ni - c};
  } else {
    sh.s_breaks.insert(sh.s_breaks.end() - 1, sh.s_breaks.back() - run);
    sh.s_counts = {ni - c, c};
  }
}

// A hole of about hole_mm x hole_mm wall cells in the middle of piece 0 (whole cells, measured at the middle).
void shape_hole(const Tract& tr, const ArtDef& ad, int ni, int nj, const PhantomDefects& d, Shaping& sh) {
  const double s_lo = sh.s_breaks.front(), s_hi = sh.s_breaks.back(), sm = 0.5 * (s_lo + s_hi);
  std::vector<Eigen::Vector2d> wall, outer;
  piece_columns(tr, ad, ad.pieces[0], sm, nj, nullptr, wall, outer);
  const double ds = (s_hi - s_lo) / ni;
  const int hi = std::clamp(static_cast<int>(std::lround(d.hole_mm / ds)), 1, ni - 2);
  // Columns from the middle one until their wall arc is closest to hole_mm.
  const int j0 = nj / 2 - 1;
  int hj = 1;
  double arc = (wall[j0 + 1] - wall[j0]).norm();
  while (j0 + hj + 1 < nj - 1) {
    const double next = arc + (wall[j0 + hj + 1] - wall[j0 + hj]).norm();
    if (std::abs(next - d.hole_mm) >= std::abs(arc - d.hole_mm)) break;
    arc = next;
    ++hj;
  }
  sh.hole_piece = 0;
  sh.hole_i0 = ni / 2 - hi / 2;
  sh.hole_i1 = sh.hole_i0 + hi;
  sh.hole_j0 = j0;
  sh.hole_j1 = j0 + hj;
}

}  // namespace

Shaping articulator_shaping(const Tract& tr, const Layout& lay, const ArtDef& ad, int ni, int nj,
                            const PhantomOptions& opt) {
  const PhantomDefects& d = opt.defects;
  Shaping sh;
  const bool tilt = d.seam && (std::abs(ad.s_hi - lay.s_lx) < 1e-9 || std::abs(ad.s_lo - lay.s_lx) < 1e-9);
  const bool window = d.wall_patch && (ad.name == "pharynx" || ad.name == "velum");
  const bool hole = d.nonmanifold == ad.name;
  if (!tilt && !window && !hole && d.open_sheet != ad.name) return sh;  // plain
  sh.s_breaks = {ad.s_lo + ad.off_s_lo, ad.s_hi - ad.off_s_hi};
  sh.s_counts = {ni};
  if (tilt) shape_tilt(tr, lay, ad, d, sh);
  if (window) shape_window(tr, lay, ad, ni, nj, d, sh);
  sh.sheet = d.open_sheet == ad.name;
  if (hole) shape_hole(tr, ad, ni, nj, d, sh);
  return sh;
}

namespace {

// s of station i for a point whose lateral coordinate is u (tilted ends move with u).
double station_s(const Shaping& sh, int i, double u) {
  size_t run = 0;
  int base = 0;
  while (run + 1 < sh.s_counts.size() && i >= base + sh.s_counts[run]) base += sh.s_counts[run++];
  double a = sh.s_breaks[run], b = sh.s_breaks[run + 1];
  if (run == 0) a += sh.tan_lo * u;
  if (run + 2 == sh.s_breaks.size()) b += sh.tan_hi * u;
  return a + (b - a) * (i - base) / sh.s_counts[run];
}

// Normals of an open sheet of wall faces towards the midline (the cavity side), as on the closed articulator.
void orient_sheet_to_axis(const Tract& tr, TriMesh& m) {
  double sum = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const Eigen::Vector3d cen = (a + b + c) / 3.0;
    sum += (b - a).cross(c - a).dot(tr.ml.point(tr.ml.to_tube(cen).x()) - cen);
  }
  if (sum < 0) m.F.col(1).swap(m.F.col(2));
}

double quad_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  return 0.5 * ((b - a).cross(c - a).norm() + (c - a).cross(d - a).norm());
}

}  // namespace

TriMesh shaped_piece(const Tract& tr, const ArtDef& ad, size_t ka, size_t kp, int ni, int nj, const Shaping& sh,
                     const PhantomOptions& opt, PhantomDefectReport& rep) {
  const Piece& pc = ad.pieces[kp];
  const int nk = ad.layers;
  const ColumnSplit* split = static_cast<int>(kp) == sh.window_piece ? &sh.split : nullptr;
  // Stations of a tilted run move with u (computed per point); the others once per station. Only the stations of
  // the window's run (both ends included) split their columns around it.
  auto moves = [&](int i) {
    return (sh.tan_lo != 0 && i < sh.s_counts.front()) || (sh.tan_hi != 0 && i > ni - sh.s_counts.back());
  };
  auto split_at = [&](int i) { return split && i >= sh.win_i0 && i <= sh.win_i1 ? split : nullptr; };
  std::vector<std::vector<Eigen::Vector2d>> wall_pts(ni + 1), outer_pts(ni + 1);
  for (int i = 0; i <= ni; ++i)
    if (!moves(i)) piece_columns(tr, ad, pc, station_s(sh, i, 0.0), nj, split_at(i), wall_pts[i], outer_pts[i]);
  auto pos = [&](int i, int j, int k) -> Eigen::Vector3d {
    const double fk = static_cast<double>(k) / nk;
    double s = station_s(sh, i, 0.0);
    Eigen::Vector2d uv = Eigen::Vector2d::Zero();
    if (!moves(i)) {
      uv = wall_pts[i][j] + fk * (outer_pts[i][j] - wall_pts[i][j]);
    } else {
      std::vector<Eigen::Vector2d> w, o;  // fixed point s = station_s(i, u(s)): converges, |tan * du/ds| << 1
      for (int it = 0; it < 30; ++it) {
        piece_columns(tr, ad, pc, s, nj, split_at(i), w, o);
        uv = w[j] + fk * (o[j] - w[j]);
        const double s_next = station_s(sh, i, uv.x());
        if (std::abs(s_next - s) < 1e-11) break;
        s = s_next;
      }
    }
    add_noise(uv, opt, ka, kp, i, j, k);
    return tr.at(s, uv);
  };
  const bool holed = static_cast<int>(kp) == sh.hole_piece;
  auto in_hole = [&](int i, int j) {
    return holed && i >= sh.hole_i0 && i < sh.hole_i1 && j >= sh.hole_j0 && j < sh.hole_j1;
  };
  auto present = [&](int i, int j, int) {
    return !(split && i >= sh.win_i0 && i < sh.win_i1 && j >= split->counts[0] && j < split->counts[0] + split->counts[1]);
  };
  TriMesh piece = lattice_surface_masked(ni, nj, nk, ad.ring, present, [&](int i, int j) { return !in_hole(i, j); },
                                         sh.sheet, pos);
  if (sh.sheet) orient_sheet_to_axis(tr, piece);
  else orient_outward(piece);
  if (holed) {
    for (int i = sh.hole_i0; i < sh.hole_i1; ++i)
      for (int j = sh.hole_j0; j < sh.hole_j1; ++j) {
        rep.hole_faces += 2;
        rep.hole_area_mm2 += quad_area(pos(i, j, 0), pos(i + 1, j, 0), pos(i + 1, j + 1, 0), pos(i, j + 1, 0));
      }
  }
  return piece;
}

void cut_from_articulators(Scene& scene, const TriMesh& cutter, const std::string& what, const PhantomOptions& opt,
                           const std::function<void(double)>& report) {
  Eigen::Vector3d pmin = cutter.V.colwise().minCoeff(), pmax = cutter.V.colwise().maxCoeff();
  for (size_t ka = 0; ka < scene.articulators.size(); ++ka) {
    Articulator& art = scene.articulators[ka];
    const Eigen::Vector3d amin = art.mesh.V.colwise().minCoeff(), amax = art.mesh.V.colwise().maxCoeff();
    if ((amin.array() > pmax.array()).any() || (amax.array() < pmin.array()).any()) continue;
    if (art.name == opt.defects.open_sheet || art.name == opt.defects.nonmanifold)
      throw InputError("phantom: " + what + " would cut articulator " + art.name +
                       ", which a defect leaves open (booleans need closed meshes); choose another articulator");
    const std::string label = "articulator " + art.name + " minus " + what;
    art.mesh = detail::mesh_boolean(art.mesh, cutter, detail::BooleanOp::difference, label.c_str());
    art.mesh.name = art.name;
    report(0.65 + 0.3 * (ka + 1) / scene.articulators.size());
  }
}

namespace {

// Keyhole section of the vestibule at s, in the (u, v) frame: slit from 1 mm inside the tube to the pocket.
std::array<Eigen::Vector2d, 8> vestibule_outline(const Tract& tr, const PhantomDefects& d, double s) {
  const double A = tr.wall(s).a, w = 0.5 * d.vestibule_slit_mm, h = 0.5 * d.vestibule_height_mm;
  const double u0 = A - 1.0, u1 = A + d.vestibule_wall_mm, u2 = u1 + d.vestibule_depth_mm;
  return {Eigen::Vector2d(u0, -w), Eigen::Vector2d(u1, -w), Eigen::Vector2d(u1, -h), Eigen::Vector2d(u2, -h),
          Eigen::Vector2d(u2, h),  Eigen::Vector2d(u1, h),  Eigen::Vector2d(u1, w),  Eigen::Vector2d(u0, w)};
}

void check_vestibule_fits(const Tract& tr, const PhantomDefects& d, double s) {
  const auto P = vestibule_outline(tr, d, s);
  const Shape W = tr.wall(s), O = tr.outer(s);
  require(W.inside(P[0].x(), P[0].y()) && W.inside(P[7].x(), P[7].y()),
          "the vestibule slit does not reach into the tube at s = " + std::to_string(s) + " mm");
  require(O.inside(P[3].x() + 1.0, P[3].y()) && O.inside(P[4].x() + 1.0, P[4].y()),
          "the vestibule pocket reaches the outer tissue surface at s = " + std::to_string(s) + " mm");
  require(std::atan2(P[5].y(), P[5].x()) < deg2rad(25.0),
          "the vestibule is too high for the mandible at s = " + std::to_string(s) + " mm (its seams are at +-30 deg)");
}

// Closed keyhole tube over [s0, s1]: the pocket and its slit, swept along the midline (lateral, +u, in the mandible).
TriMesh vestibule_mesh(const Tract& tr, const Layout& lay, const PhantomOptions& opt, PhantomDefectReport& rep) {
  const PhantomDefects& d = opt.defects;
  const double sc = 0.5 * (lay.s_v1 + lay.s_lp), s0 = sc - 0.5 * d.vestibule_length_mm, s1 = sc + 0.5 * d.vestibule_length_mm;
  require(s0 > lay.s_v1 + 1.0 && s1 < lay.s_lp - 1.0, "the vestibule is longer than the mandible's stretch of the mouth");
  for (double s : {s0, sc, s1}) check_vestibule_fits(tr, d, s);
  const double spacing = 0.4 / opt.resolution;
  const auto Pc = vestibule_outline(tr, d, sc);
  std::vector<int> edge_of, step_of, per_edge(8);
  for (int e = 0; e < 8; ++e) {
    per_edge[e] = std::max(1, static_cast<int>(std::ceil((Pc[(e + 1) % 8] - Pc[e]).norm() / spacing)));
    for (int q = 0; q < per_edge[e]; ++q) {
      edge_of.push_back(e);
      step_of.push_back(q);
    }
  }
  const int nj = static_cast<int>(edge_of.size());
  const int ni = std::max(8, static_cast<int>(std::ceil(d.vestibule_length_mm * opt.resolution / 0.5)));
  auto s_of = [&](int i) { return s0 + (s1 - s0) * i / ni; };
  TriMesh m = tube_surface(
      ni, nj,
      [&](int i, int j) {
        const auto P = vestibule_outline(tr, d, s_of(i));
        const int e = edge_of[j];
        return tr.at(s_of(i), P[e] + (P[(e + 1) % 8] - P[e]) * (static_cast<double>(step_of[j]) / per_edge[e]));
      },
      [&](int i) {
        const auto P = vestibule_outline(tr, d, s_of(i));
        return tr.at(s_of(i), Eigen::Vector2d(P[1].x() + 0.25, 0.0));  // sees the whole keyhole (star-shaped)
      });
  orient_outward(m);
  m.name = "vestibule";
  rep.vestibule_s_begin_mm = s0;
  rep.vestibule_s_end_mm = s1;
  rep.vestibule_slit_mm = d.vestibule_slit_mm;
  rep.vestibule_wall_mm = d.vestibule_wall_mm;
  return m;
}

// `fins` triangles, each on the first edge of an evenly spaced face and 0.4 mm deep into the material.
void add_fins(TriMesh& m, int fins) {
  const int nf = m.num_faces(), nv = m.num_vertices();
  if (fins <= 0 || nf == 0) return;
  m.V.conservativeResize(nv + fins, 3);
  m.F.conservativeResize(nf + fins, 3);
  for (int q = 0; q < fins; ++q) {
    const int f = static_cast<int>((2LL * q + 1) * nf / (2LL * fins));
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    const Eigen::Vector3d A = m.V.row(a), B = m.V.row(b), C = m.V.row(c);
    const Eigen::Vector3d n = (B - A).cross(C - A).normalized();
    m.V.row(nv + q) = (0.5 * (A + B) - 0.4 * n).transpose();
    m.F.row(nf + q) << b, a, nv + q;
  }
}

}  // namespace

int count_nonmanifold_edges(const TriMesh& m) {
  std::map<std::pair<int, int>, int> uses;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int e = 0; e < 3; ++e) {
      const int a = m.F(f, e), b = m.F(f, (e + 1) % 3);
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  int n = 0;
  for (const auto& [edge, count] : uses) n += count > 2;
  return n;
}

void apply_mesh_defects(const Tract& tr, const Layout& lay, const std::vector<double>& ring_s, PhantomResult& res,
                        const PhantomOptions& opt, const std::function<void(double)>& report) {
  const PhantomDefects& d = opt.defects;
  PhantomDefectReport& rep = res.defects;
  if (d.wall_patch) {
    rep.applied.push_back("wall_patch");
    const auto [sa, sb] = wall_patch_range(lay, d);
    rep.patch_s_begin_mm = sa;
    rep.patch_s_end_mm = sb;
    rep.patch_width_mm = d.wall_patch_width_mm;
    rep.patch_angle_deg = d.wall_patch_angle_deg;
    rep.patch_area_mm2 = (sb - sa) * d.wall_patch_width_mm;
  }
  if (d.gap) rep.applied.push_back("gap");
  if (d.seam) {
    rep.applied.push_back("seam");
    rep.seam_s_mm = lay.s_lx;
    rep.seam_angle_deg = d.seam_angle_deg;
  }
  if (d.vestibule) {
    rep.applied.push_back("vestibule");
    const TriMesh v = vestibule_mesh(tr, lay, opt, rep);
    const TriMesh local =
        local_truth_tube(tr, ring_s, res.counts.cavity_columns, rep.vestibule_s_begin_mm, rep.vestibule_s_end_mm);
    const TriMesh inside = detail::mesh_boolean(v, local, detail::BooleanOp::intersection, "the vestibule");
    rep.vestibule_volume_mm3 = signed_volume(v) - signed_volume(inside);
    cut_from_articulators(res.scene, v, "the vestibule", opt, report);
  }
  if (!d.open_sheet.empty()) {
    rep.applied.push_back("open_sheet");
    rep.open_sheet = d.open_sheet;
  }
  if (!d.nonmanifold.empty()) {
    rep.applied.push_back("nonmanifold");
    rep.nonmanifold = d.nonmanifold;
    for (auto& a : res.scene.articulators)
      if (a.name == d.nonmanifold) {
        add_fins(a.mesh, d.fins);
        rep.nonmanifold_edges = count_nonmanifold_edges(a.mesh);
      }
  }
}

}  // namespace vtrecon::phantom

namespace vtrecon {
std::vector<std::string> phantom_defect_names() {
  return {"wall_patch", "gap", "seam", "vestibule", "open_sheet", "nonmanifold"};
}
}  // namespace vtrecon
