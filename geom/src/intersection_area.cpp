#include <vtrecon/geom/intersection_area.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <vtrecon/error.hpp>

namespace vtrecon {
namespace {

struct Edge {
  Point2 a, b;
};

// The rings of a polygon as directed edges with the region on their left (outer CCW, holes CW), plus a y-binned
// index for even-odd point tests and crossing searches.
class EdgeSet {
 public:
  explicit EdgeSet(const PolygonWithHoles2& p) {
    add(p.outer, true);
    for (const Ring2& h : p.holes) add(h, false);
    if (edges_.empty()) return;
    lo_ = hi_ = edges_[0].a.y();
    for (const Edge& e : edges_) {
      lo_ = std::min({lo_, e.a.y(), e.b.y()});
      hi_ = std::max({hi_, e.a.y(), e.b.y()});
    }
    bins_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(edges_.size()))));
    step_ = std::max(hi_ - lo_, 1e-300) / bins_;
    std::vector<int> count(bins_ + 1, 0);
    for_each_bin_of_edges([&](int bin, int) { ++count[bin + 1]; });
    for (int k = 0; k < bins_; ++k) count[k + 1] += count[k];
    start_ = count;
    items_.resize(count.back());
    for_each_bin_of_edges([&](int bin, int e) { items_[count[bin]++] = e; });
  }
  const std::vector<Edge>& edges() const { return edges_; }
  bool empty() const { return edges_.empty(); }

  // Even-odd: a horizontal ray to +x crosses the boundary an odd number of times (half-open rule in y).
  bool inside(const Point2& p) const {
    if (edges_.empty() || p.y() < lo_ || p.y() > hi_) return false;
    bool in = false;
    const int bin = bin_of(p.y());
    for (int k = start_[bin]; k < start_[bin + 1]; ++k) {
      const Edge& e = edges_[items_[k]];
      if ((e.a.y() > p.y()) == (e.b.y() > p.y())) continue;
      const double x = e.a.x() + (p.y() - e.a.y()) / (e.b.y() - e.a.y()) * (e.b.x() - e.a.x());
      if (x > p.x()) in = !in;
    }
    return in;
  }
  // Calls f(edge) for every edge whose y-range may overlap [y0, y1] (an edge spanning several bins comes once per bin).
  template <class F>
  void for_each_in_y(double y0, double y1, F&& f) const {
    if (edges_.empty() || y1 < lo_ || y0 > hi_) return;
    const int b0 = bin_of(y0), b1 = bin_of(y1);
    for (int bin = b0; bin <= b1; ++bin)
      for (int k = start_[bin]; k < start_[bin + 1]; ++k) f(items_[k]);
  }
  int bin_of(double y) const { return std::clamp(static_cast<int>((y - lo_) / step_), 0, bins_ - 1); }

 private:
  void add(const Ring2& r, bool outer) {
    const int n = static_cast<int>(r.size());
    if (n < 3) return;
    for (int i = 0; i < n; ++i)
      if (!r[i].allFinite())
        throw InputError("intersection_area: " + std::string(outer ? "outer ring" : "hole") + " vertex " +
                         std::to_string(i) + " is not finite; expected finite coordinates (mm)");
    const bool flip = (signed_area(r) > 0) != outer;
    for (int i = 0; i < n; ++i) {
      const Point2& a = r[i];
      const Point2& b = r[(i + 1) % n];
      if (a == b) continue;
      edges_.push_back(flip ? Edge{b, a} : Edge{a, b});
    }
  }
  template <class F>
  void for_each_bin_of_edges(F&& f) const {
    for (int e = 0; e < static_cast<int>(edges_.size()); ++e) {
      const int b0 = bin_of(std::min(edges_[e].a.y(), edges_[e].b.y()));
      const int b1 = bin_of(std::max(edges_[e].a.y(), edges_[e].b.y()));
      for (int bin = b0; bin <= b1; ++bin) f(bin, e);
    }
  }
  std::vector<Edge> edges_;
  double lo_ = 0, hi_ = 0, step_ = 1;
  int bins_ = 1;
  std::vector<int> start_, items_;
};

double orient(const Point2& p, const Point2& q, const Point2& r) {
  return (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
}

// Twice the signed area swept by the pieces of `from`'s edges that bound the intersection (sum of p x q over them).
// A piece off the boundary of `in` counts when it lies inside `in`. A piece on that boundary (a collinear overlap)
// counts only from a's side (`shared_here`) and only when the strip just left of it is inside `in`, i.e. both
// boundaries run the same way there; running opposite ways, the polygons merely touch.
double inside_contribution(const EdgeSet& from, const EdgeSet& in, bool shared_here) {
  double twice = 0.0;
  std::vector<double> ts;
  for (const Edge& e : from.edges()) {
    ts.assign({0.0, 1.0});
    const Point2 d = e.b - e.a;
    // Edges spanning several bins are met more than once; their repeated split parameters make empty pieces.
    in.for_each_in_y(std::min(e.a.y(), e.b.y()), std::max(e.a.y(), e.b.y()), [&](int k) {
      const Edge& f = in.edges()[k];
      if (std::max(f.a.x(), f.b.x()) < std::min(e.a.x(), e.b.x()) ||
          std::min(f.a.x(), f.b.x()) > std::max(e.a.x(), e.b.x()))
        return;
      const double o1 = orient(f.a, f.b, e.a), o2 = orient(f.a, f.b, e.b);
      const double o3 = orient(e.a, e.b, f.a), o4 = orient(e.a, e.b, f.b);
      // Split wherever the other boundary meets this edge, touching included; the probes below classify.
      if ((o1 > 0 && o2 > 0) || (o1 < 0 && o2 < 0) || (o3 > 0 && o4 > 0) || (o3 < 0 && o4 < 0)) return;
      if (o1 != o2) {
        ts.push_back(std::clamp(o1 / (o1 - o2), 0.0, 1.0));
      } else {  // collinear: split at the other edge's ends
        const double l2 = d.squaredNorm();
        for (const Point2& q : {f.a, f.b}) ts.push_back(std::clamp((q - e.a).dot(d) / l2, 0.0, 1.0));
      }
    });
    std::sort(ts.begin(), ts.end());
    const Point2 normal = Point2(-d.y(), d.x()).normalized();
    for (size_t k = 0; k + 1 < ts.size(); ++k) {
      if (ts[k + 1] <= ts[k]) continue;
      const Point2 p = e.a + ts[k] * d, q = e.a + ts[k + 1] * d;
      const Point2 m = 0.5 * (p + q);
      // Probes just left and right of the piece: they differ exactly when the piece lies on `in`'s boundary.
      const Point2 off = 1e-9 * std::max(1.0, m.cwiseAbs().maxCoeff()) * normal;
      const bool left = in.inside(m + off);
      const bool take = left && (shared_here || in.inside(m - off));
      if (take) twice += p.x() * q.y() - p.y() * q.x();
    }
  }
  return twice;
}

}  // namespace

double intersection_area(const PolygonWithHoles2& a, const PolygonWithHoles2& b) {
  const EdgeSet ea(a), eb(b);
  if (ea.empty() || eb.empty()) return 0.0;
  const double twice = inside_contribution(ea, eb, true) + inside_contribution(eb, ea, false);
  return std::max(0.0, 0.5 * twice);
}

}  // namespace vtrecon
