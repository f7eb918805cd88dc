// GC and LoS on the default phantom (0.5 mm gaps, 1 mm overlaps, all side branches), planes every 2 mm along the
// exact midline, against the phantom's exact tube areas (stations away from the branches), and again with the
// phantom rotated and translated. Seeds are the midline points (DESIGN: "seeded from the midline point").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/cavity/detect_boundary_gc.hpp>
#include <vtrecon/cavity/detect_boundary_los.hpp>
#include <vtrecon/geom/embree_scene.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/geom/slice_mesh.hpp>

using namespace vtrecon;

namespace {

struct Errors {
  std::vector<double> rel;  // |area - exact| / exact
  int leaks = 0, errors = 0, planes = 0;
  double quantile(double q) const {
    if (rel.empty()) return INFINITY;
    std::vector<double> v = rel;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
  }
};

struct Run {
  Errors gc, los;
  int seam_planes = 0;  // planes inside a longitudinal gap: the section really is open there
};

Run run(const PhantomResult& ph) {
  std::vector<MeshView> views;
  for (const Articulator& a : ph.scene.articulators)
    views.push_back({a.mesh.V.data(), a.mesh.num_vertices(), a.mesh.F.data(), a.mesh.num_faces()});
  const EmbreeScene scene(views);
  Run r;
  for (size_t k = 0; k < ph.stations.size(); k += 2) {  // stations are 1 mm apart: planes every 2 mm
    const PhantomStation& st = ph.stations[k];
    const double s = st.s_mm;
    if (st.near_branch || s < 2.0 || s > ph.midline.length() - 2.0) continue;
    Plane plane;
    plane.origin = st.origin;
    plane.normal = st.normal;
    plane.u = st.u;
    plane.v = st.v;
    // A plane inside the slab of a longitudinal gap (the gap between two articulators that follow each other
    // along the tract) cuts one of them not at all: its section is open over a wide angle, no 2D method can close
    // it, and the methods must report a leak there. Such planes are counted, and leaks are accepted only there.
    bool in_seam = false;
    for (const PhantomSeam& sm : ph.seams)
      if (sm.longitudinal && sm.kind == "gap" && std::abs(s - sm.s_mm) < sm.value_mm + 0.5) in_seam = true;
    if (in_seam) ++r.seam_planes;
    const Point2 seed(0, 0);  // the midline point is the plane origin
    const double window = std::max(st.semi_u_mm, st.semi_v_mm) + ph.tissue_mm + 10.0;
    const SliceResult cut = slice_scene(scene, plane);
    GcOptions gc;
    gc.window.radius_mm = window;
    gc.r_min_mm = 0.5;
    LosOptions los;
    los.max_distance_mm = window;
    auto record = [&](Errors& e, auto&& f) {
      ++e.planes;
      try {
        const Section sec = f();
        if (sec.diagnostics.leaked) {
          if (!in_seam) {
            ++e.leaks;
            std::printf("  s = %.1f leaks: %s\n", s, sec.diagnostics.message.c_str());
          }
          return;
        }
        if (in_seam) return;
        e.rel.push_back(std::abs(sec.area - st.area_mm2) / st.area_mm2);
      } catch (const Error& ex) {
        ++e.errors;
        std::printf("  s = %.1f: %s\n", s, ex.what());
      }
    };
    record(r.gc, [&] { return detect_boundary_gc(cut.slice, seed, gc); });
    record(r.los, [&] { return detect_boundary_los(scene, plane, seed, los); });
  }
  std::printf("planes inside a longitudinal gap (section open, leak expected): %d\n", r.seam_planes);
  for (auto [name, e] : {std::pair<const char*, const Errors*>{"GC", &r.gc}, {"LoS", &r.los}})
    std::printf("%-3s planes %d leaks %d errors %d  area error median %.3f%% p95 %.3f%% max %.3f%%\n", name, e->planes,
                e->leaks, e->errors, 100 * e->quantile(0.5), 100 * e->quantile(0.95), 100 * e->quantile(1.0));
  return r;
}

PhantomOptions default_options() {
  PhantomOptions o;
  o.area_function = area_function_preset("a");
  o.branches = phantom_branch_names();
  o.gap_mm = 0.5;
  o.overlap_mm = 1.0;
  return o;
}

void expect_issue_targets(const Run& r) {
  for (const Errors* e : {&r.gc, &r.los}) {
    EXPECT_GT(e->planes, 20);
    EXPECT_EQ(e->leaks, 0);
    EXPECT_EQ(e->errors, 0);
    EXPECT_LE(e->quantile(0.5), 0.005);
    EXPECT_LE(e->quantile(0.95), 0.02);
  }
}

}  // namespace

TEST(BoundaryPhantom, DefaultPhantomMainTube) {
  const PhantomResult ph = make_phantom(default_options());
  expect_issue_targets(run(ph));
}

TEST(BoundaryPhantom, RotatedTranslatedPhantom) {
  PhantomOptions o = default_options();
  Eigen::Affine3d T = Eigen::Translation3d(120.0, -35.0, 410.0) *
                      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  o.placement = T.matrix();
  const PhantomResult ph = make_phantom(o);
  expect_issue_targets(run(ph));
}
