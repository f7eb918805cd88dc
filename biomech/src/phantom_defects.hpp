#pragma once
// Internal to biomech/: the defects of real models that `make_phantom` can add (PhantomDefects, docs/phantom.md).
// Articulator meshes change; the ground-truth cavity never does.
#include <functional>
#include <string>
#include <vector>

#include <vtrecon/biomech/make_phantom.hpp>

#include "phantom_geometry.hpp"

namespace vtrecon::phantom {

// How one articulator's lattice departs from the plain one. Default-constructed = plain.
struct Shaping {
  std::vector<double> s_breaks;   // ends of the station runs along s: s_lo, ..., s_hi (empty = plain)
  std::vector<int> s_counts;      // stations per run (sum = ni)
  double tan_lo = 0, tan_hi = 0;  // tilted ends: s_lo(u) = s_breaks.front() + tan_lo * u (likewise s_hi)
  int window_piece = -1;          // piece with a window through the tissue (wall patch) ...
  ColumnSplit split;              // ... its columns ...
  int win_i0 = 0, win_i1 = 0;     // ... and its stations: cells [win_i0, win_i1) x the split's middle run
  bool sheet = false;             // only the cavity-facing faces
  int hole_piece = -1, hole_i0 = 0, hole_i1 = 0, hole_j0 = 0, hole_j1 = 0;  // wall faces left out

  bool tilted() const { return tan_lo != 0 || tan_hi != 0; }
  bool plain() const { return s_breaks.empty(); }
};

void validate_defect_options(const PhantomOptions& opt);

// [s_begin, s_end] of the wall patch: centred on wall_patch_s_mm, or on the pharynx | velum seam (the patch then
// spans both articulators, the pharynx alone being too short for 30 mm).
std::pair<double, double> wall_patch_range(const Layout& lay, const PhantomDefects& d);

// The shaping of articulator `ad` (plain unless a defect concerns it). ni, nj: its station and column counts.
Shaping articulator_shaping(const Tract& tr, const Layout& lay, const ArtDef& ad, int ni, int nj,
                            const PhantomOptions& opt);

// One piece of a shaped articulator (oriented; an open sheet faces the cavity). Records what it realised in rep.
TriMesh shaped_piece(const Tract& tr, const ArtDef& ad, size_t ka, size_t kp, int ni, int nj, const Shaping& sh,
                     const PhantomOptions& opt, PhantomDefectReport& rep);

// Subtracts the closed mesh `cutter` from every articulator whose box it meets (CGAL corefinement). InputError
// when one of them is left open by a defect (a boolean needs closed meshes).
void cut_from_articulators(Scene& scene, const TriMesh& cutter, const std::string& what, const PhantomOptions& opt,
                           const std::function<void(double)>& report);

int count_nonmanifold_edges(const TriMesh& m);  // edges with more than two faces

TriMesh local_truth_tube(const Tract& tr, const std::vector<double>& ring_s, int gnj, double s0, double s1);

// After the side branches: the vestibule (cut from the articulators), the fins of the non-manifold articulator,
// and the report of every applied defect.
void apply_mesh_defects(const Tract& tr, const Layout& lay, const std::vector<double>& ring_s, PhantomResult& res,
                        const PhantomOptions& opt, const std::function<void(double)>& report);

}  // namespace vtrecon::phantom
