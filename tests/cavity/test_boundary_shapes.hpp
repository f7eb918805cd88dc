#pragma once
// The thesis' 2D boundary situations (ch. 8.1, figs. 8.2-8.9) as labelled plane slices with exact expected areas,
// and their extrusion into prisms for the ray-cast method (LoS casts in the mid-plane z = 0).
#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include <vtrecon/geom/embree_scene.hpp>
#include <vtrecon/geom/plane_slice.hpp>
#include <vtrecon/geom/polygon.hpp>

namespace vtrecon::test {

inline Ring2 ccw(Ring2 r) {
  if (signed_area(r) < 0) std::reverse(r.begin(), r.end());
  return r;
}
inline Ring2 rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

struct Situation {
  std::vector<Ring2> rings;    // closed sections, CCW
  std::vector<int> articulator;
  Point2 seed{10, 10};
  double expected_area = 400.0;  // the region with gaps bridged straight and overlaps resolved
  void add(const Ring2& r, int a) {
    rings.push_back(ccw(r));
    articulator.push_back(a);
  }
  PlaneSlice slice() const {
    PlaneSlice s;
    for (size_t i = 0; i < rings.size(); ++i) s.chains.push_back({rings[i], true, articulator[i]});
    return s;
  }
};

// Walls and floor (articulator 0) with their inner faces on x = 0, x = 20, y = 0, walls up to `wall_top`.
inline Ring2 u_shape(double wall_top) {
  return {{-2, -2}, {22, -2}, {22, wall_top}, {20, wall_top}, {20, 0}, {0, 0}, {0, wall_top}, {-2, wall_top}};
}

// Fig. 8.2: a region enclosed by two perfectly aligned polygons.
inline Situation aligned() {
  Situation s;
  s.add(u_shape(20), 0);
  s.add(rect(-2, 20, 22, 22), 1);
  return s;
}

// Fig. 8.3 a: a 0.5 mm gap between each wall and the lid (the lid spans x = 0..20 only, walls end at y = 19.5).
inline Situation gap() {
  Situation s;
  s.add(u_shape(19.5), 0);
  s.add(rect(0, 20, 20, 22), 1);
  return s;
}

// Fig. 8.3 b: the walls overlap the lid by 1 mm.
inline Situation overlap() {
  Situation s;
  s.add(u_shape(21), 0);
  s.add(rect(-2, 20, 22, 22), 1);
  return s;
}

// Fig. 8.3 c: both: a tilted lid leaves a gap over the left wall (0.2 mm at x = -2) and overlaps the right wall.
// The region under the lid line y = 20.2 - 0.4 (x + 2) / 24 over x = 0..20 has area exactly 400.
inline Situation gap_and_overlap() {
  Situation s;
  s.add(u_shape(20), 0);
  s.add({{-2, 20.2}, {22, 19.8}, {22, 22}, {-2, 22}}, 1);
  return s;
}

// Fig. 8.3 d / 8.5: the lid's lower boundary zigzags across the wall tops (+-0.05 mm), crossing them several times:
// closed lenses between consecutive crossings (slivers) and wedges opening into the region at x = 0 and x = 20
// (tails). Region: x = 0..20 under the lid, whose bottom rises to 20.05 at x = 0 and x = 20:
// 400 + 2 * (0.5 * 0.05 / 2) = 400.025.
inline Situation tails_and_slivers() {
  Situation s;
  s.add(u_shape(20), 0);
  s.add({{-2, 20.05}, {-1.5, 19.95}, {-1, 20.05}, {-0.5, 19.95}, {0, 20.05}, {0.5, 20}, {19.5, 20}, {20, 20.05},
         {20.5, 19.95}, {21, 20.05}, {21.5, 19.95}, {22, 20.05}, {22, 22}, {-2, 22}},
        1);
  s.expected_area = 400.025;
  return s;
}

// Fig. 8.9 b: an L-shaped (concave) region x in [0, 20] x [0, 6] union [0, 6] x [6, 20] that one circle cannot fill,
// with a 0.3 mm slit between the two articulators at its lower right end (bridged straight at x = 20).
inline Situation concave_three_circles() {
  Situation s;
  s.add({{-2, -2}, {22, -2}, {22, 0}, {0, 0}, {0, 22}, {-2, 22}}, 0);
  s.add({{20, 0.3}, {22, 0.3}, {22, 22}, {0, 22}, {0, 20}, {6, 20}, {6, 6}, {20, 6}}, 1);
  s.seed = {3, 3};
  s.expected_area = 20 * 6 + 6 * 14;  // 204
  return s;
}

// The aligned box with an articulator section (4 x 4) inside the air: a polygon with a hole.
inline Situation island() {
  Situation s = aligned();
  s.add(rect(8, 8, 12, 12), 2);
  s.seed = {3, 3};
  s.expected_area = 400 - 16;
  return s;
}

// A side cavity (x in [22, 28]) beside the main region (x in [0, 20]) through a channel y in [9, 9 + w] across the
// right wall (x in [20, 22]). Every piece is its own block, aligned exactly.
inline Situation side_cavity(double w) {
  Situation s;
  s.add(rect(-2, -2, 30, 0), 0);
  s.add(rect(-2, 20, 30, 22), 1);
  s.add(rect(-2, 0, 0, 20), 2);
  s.add(rect(20, 0, 22, 9), 3);
  s.add(rect(20, 9 + w, 22, 20), 3);
  s.add(rect(28, 0, 30, 20), 4);
  s.seed = {10, 10};
  s.expected_area = 400 + 2 * w + 120;
  return s;
}

// Prisms z in [-5, 5] over closed rings (side walls only, outward oriented): the LoS test scene.
struct PrismScene {
  std::vector<std::vector<double>> V;
  std::vector<std::vector<int>> F;
  std::vector<MeshView> views;
  explicit PrismScene(const Situation& s) {
    // One geometry per articulator (geometry id == articulator index), several rings may share one.
    const int na = *std::max_element(s.articulator.begin(), s.articulator.end()) + 1;
    V.resize(na);
    F.resize(na);
    for (size_t k = 0; k < s.rings.size(); ++k) {
      std::vector<double>& v = V[s.articulator[k]];
      std::vector<int>& f = F[s.articulator[k]];
      const Ring2& r = s.rings[k];
      const int base = static_cast<int>(v.size() / 3);
      const int n = static_cast<int>(r.size());
      for (const Point2& p : r) v.insert(v.end(), {p.x(), p.y(), -5.0});
      for (const Point2& p : r) v.insert(v.end(), {p.x(), p.y(), 5.0});
      for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        f.insert(f.end(), {base + i, base + j, base + n + j});
        f.insert(f.end(), {base + i, base + n + j, base + n + i});
      }
    }
    for (int a = 0; a < na; ++a)
      views.push_back({V[a].data(), static_cast<int>(V[a].size() / 3), F[a].data(), static_cast<int>(F[a].size() / 3)});
  }
};

}  // namespace vtrecon::test
