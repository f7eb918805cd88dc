#pragma once
// Local repair of a deformed tetrahedral mesh whose boundary is prescribed: the nodes around inverted or flat
// elements are moved, interior nodes freely and boundary nodes by sliding along the surface they lie on, so the
// domain and its surface do not change, only where the nodes sit on them.
//
// Why: a deforming mesh (deform_tet_mesh.hpp) places its boundary nodes at fixed barycentric points of every frame's
// surface and extends the motion inside. An element whose four nodes all lie on the boundary, which Mesh_3 makes in
// narrow parts of a tract, cannot be helped by the interior extension: when the walls shear past each other
// (the tongue sliding under the palate) it flattens and inverts, and the whole mesh had to be remeshed. Letting the
// nodes of such elements slide along the wall is what an ALE solver allows anyway (only the domain is prescribed).
//
// Method: "smart" smoothing (Freitag & Plassmann 2000), a Gauss-Seidel sweep in node order over the nodes within
// `rings` element rings of a bad element; each node tries its neighbours' mean and steps along the volume gradient
// of the worst element around it, boundary nodes projected back onto the surface patch around them, and keeps the
// candidate that raises the worst quality of its star (inverted elements rank below all others, by signed volume).
// Deterministic (fixed order, no randomness); the result depends only on the mesh and the surface.
#include <vector>

#include <vtrecon/mesh/map_boundary_nodes.hpp>
#include <vtrecon/mesh/tet_mesh.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct UntangleOptions {
  // An element with a smaller dihedral angle than this (degrees), or a radius-edge ratio above 0.612 x 70.53 / this
  // (7.2 for 6 degrees: the same scale), is bad: its nodes and their neighbourhood move.
  // The deforming mesh passes its remesh bound (5 degrees) plus a margin, so that repaired elements are not left
  // just at the bound.
  double bad_dihedral_deg = 6.0;
  // Sweeps over the movable nodes; each sweep is O(movable nodes x star size). 30 sweeps repair the shear of a
  // frame step in the phantom sequences in a few sweeps; the rest is a bound for meshes that cannot be repaired.
  int max_sweeps = 30;
  // Element rings around bad elements whose nodes may move: 2 gives the bad element's nodes room (their neighbours
  // can move out of the way) while the rest of the mesh keeps the extension's positions exactly.
  int rings = 2;
  // A boundary node slides only where the faces around it turn by at most this angle (degrees) from its own face:
  // across a sharper crease sliding would cut the corner and change the domain. 30 degrees passes the lofted walls
  // (their neighbouring faces turn by a few degrees) and stops at the rims of openings and at real edges.
  double feature_angle_deg = 30.0;
};

struct UntangleResult {
  int bad_before = 0, bad_after = 0;  // elements below bad_dihedral_deg (inverted included)
  int inverted_before = 0, inverted_after = 0;
  int moved_nodes = 0;                // nodes whose position changed
  int slid_boundary_nodes = 0;        // of which on the boundary (moved along the surface)
  int sweeps = 0;
};

// Moves nodes of `mesh` in place. `surface` is the surface the boundary nodes lie on (the frame's), `map` gives each
// boundary node's face on it (its faces index `surface`). A boundary node slides only inside a patch of one surface
// label (the faces around its face), so the rims between labels (inlet, outlet, articulators) keep their nodes.
// InputError when the map's faces do not index `surface`.
UntangleResult untangle_tet_mesh(TetMesh& mesh, const TriMesh& surface, const BoundaryNodeMap& map,
                                 const UntangleOptions& options = {});

}  // namespace vtrecon
