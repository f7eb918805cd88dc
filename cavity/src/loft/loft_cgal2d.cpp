// The CGAL 2D side of the lofts: constrained Delaunay caps and exact clipping to convex cells.
#include "loft/loft_cgal2d.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <list>
#include <unordered_map>

#include <vtrecon/error.hpp>

namespace vtrecon::detail {

namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

struct FaceInfo {
  int nesting = -1;
  bool in_domain() const { return nesting % 2 == 1; }
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, Epick>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Epick>;
using Fb = CGAL::Constrained_triangulation_face_base_2<Epick, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// No_constraint_intersection_tag: crossing constraints would need Steiner points, which would change the
// vertex set (and so the connectivity contract); CGAL throws instead and we report the section.
using CDT = CGAL::Constrained_Delaunay_triangulation_2<Epick, Tds, CGAL::No_constraint_intersection_tag>;

// Marks faces by nesting depth of constraint rings, the standard CGAL polygon-with-holes recipe.
void mark_domains(CDT& cdt, CDT::Face_handle start, int index, std::list<CDT::Edge>& border) {
  if (start->info().nesting != -1) return;
  std::list<CDT::Face_handle> queue{start};
  while (!queue.empty()) {
    CDT::Face_handle fh = queue.front();
    queue.pop_front();
    if (fh->info().nesting != -1) continue;
    fh->info().nesting = index;
    for (int i = 0; i < 3; ++i) {
      CDT::Edge e(fh, i);
      CDT::Face_handle n = fh->neighbor(i);
      if (n->info().nesting == -1) {
        if (cdt.is_constrained(e))
          border.push_back(e);
        else
          queue.push_back(n);
      }
    }
  }
}

CGAL::Polygon_2<Epeck> to_epeck(const Ring2& r, bool ccw) {
  CGAL::Polygon_2<Epeck> p;
  for (const Point2& q : r) p.push_back(Epeck::Point_2(q.x(), q.y()));
  if (p.size() >= 3 && p.is_simple()) {
    if (ccw != (p.orientation() == CGAL::COUNTERCLOCKWISE)) p.reverse_orientation();
  }
  return p;
}

bool usable(const CGAL::Polygon_2<Epeck>& p) { return p.size() >= 3 && p.is_simple() && p.area() != 0; }

}  // namespace

std::vector<std::array<int, 3>> triangulate_rings(const std::vector<Ring2>& rings, const std::string& context) {
  CDT cdt;
  int offset = 0;
  std::vector<CDT::Vertex_handle> handles;
  try {
    for (const Ring2& r : rings) {
      const int n = static_cast<int>(r.size());
      handles.clear();
      for (int i = 0; i < n; ++i) {
        const size_t before = cdt.number_of_vertices();
        CDT::Vertex_handle v = cdt.insert(Epick::Point_2(r[i].x(), r[i].y()));
        if (cdt.number_of_vertices() == before)
          throw InputError(context + ": contour vertex " + std::to_string(i) +
                           " coincides with another contour vertex (rings touch); expected disjoint simple rings");
        v->info() = offset + i + 1;  // stored one-based
        handles.push_back(v);
      }
      for (int i = 0; i < n; ++i) cdt.insert_constraint(handles[i], handles[(i + 1) % n]);
      offset += n;
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(context + ": contour edges cross each other (self-intersecting polygon or overlapping "
                               "holes); expected simple, disjoint rings");
  }
  if (static_cast<int>(cdt.number_of_vertices()) != offset)
    throw InputError(context + ": contour has repeated vertices; expected " + std::to_string(offset) +
                     " distinct vertices, found " + std::to_string(cdt.number_of_vertices()));
  for (CDT::Face_handle f : cdt.all_face_handles()) f->info().nesting = -1;
  std::list<CDT::Edge> border;
  mark_domains(cdt, cdt.infinite_face(), 0, border);
  while (!border.empty()) {
    CDT::Edge e = border.front();
    border.pop_front();
    CDT::Face_handle n = e.first->neighbor(e.second);
    if (n->info().nesting == -1) mark_domains(cdt, n, e.first->info().nesting + 1, border);
  }
  std::vector<std::array<int, 3>> tris;
  for (CDT::Face_handle f : cdt.finite_face_handles()) {
    if (!f->info().in_domain()) continue;
    // Finite faces of a CGAL triangulation are counter-clockwise.
    tris.push_back({f->vertex(0)->info() - 1, f->vertex(1)->info() - 1, f->vertex(2)->info() - 1});
  }
  return tris;
}

std::vector<Ring2> clip_ring_to_convex(const Ring2& ring, const Ring2& cell) {
  CGAL::Polygon_2<Epeck> pa = to_epeck(ring, true), pc = to_epeck(cell, true);
  std::vector<Ring2> out;
  if (!usable(pa) || !usable(pc)) return out;
  std::vector<CGAL::Polygon_with_holes_2<Epeck>> parts;
  CGAL::intersection(pa, pc, std::back_inserter(parts));
  for (const auto& p : parts) {
    Ring2 r;
    for (auto v = p.outer_boundary().vertices_begin(); v != p.outer_boundary().vertices_end(); ++v)
      r.emplace_back(CGAL::to_double(v->x()), CGAL::to_double(v->y()));
    if (r.size() >= 3) out.push_back(std::move(r));
  }
  return out;
}

}  // namespace vtrecon::detail
