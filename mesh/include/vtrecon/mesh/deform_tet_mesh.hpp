#pragma once
// A deforming tetrahedral mesh for moving-domain (ALE) solvers: one reference mesh whose nodes follow a moving
// surface of fixed connectivity, the connectivity of the tetrahedra never changing (thesis eqs. 9.24-9.26).
//
// Boundary nodes: mapped once onto the reference surface (map_boundary_nodes.hpp: nearest triangle, barycentric
// coordinates) and placed on every frame's surface at the same barycentric point, so they lie exactly on its
// triangles. Interior nodes: the boundary displacement d is extended into the domain by solving the stiffened
// Laplace equation div(w grad d) = 0 with P1 finite elements on the reference mesh, d given on the boundary
// (Dirichlet). The element weight w_e = (mean tet volume / V_e)^stiffening makes small elements stiffer, so the
// small cells of narrow constrictions move almost rigidly while large ones absorb the deformation (the Jacobian-based
// stiffening of Tezduyar et al. 1992, with chi = `stiffening`). Affine motions (translations, rotations, stretches)
// are reproduced exactly whatever chi: the least-squares affine fit of the boundary displacement moves every node, and
// only the rest of the boundary displacement is extended by the stiffened Laplacian. Without that split a stiffened
// extension bends an affine field: at an interior node i the P1 residual of an affine d = C x + c is
// sum_e w_e V_e grad(phi_i)|_e . C, which vanishes for equal weights (sum_e V_e grad(phi_i)|_e = integral of
// grad(phi_i) = 0) but not when w_e differs between the elements around i. With chi = 0 the split changes nothing
// (the P1 harmonic extension reproduces linear fields). Why a (stiffened) harmonic extension rather than
// linear elasticity: it is one scalar SPD system for all three components (factorised once per reference mesh by a
// sparse Cholesky, then three back-substitutions per frame: milliseconds), it is what eqs. 9.24-9.26 state, and the
// stiffening gives the quality protection of elasticity for small cells. The factorisation is deterministic, so
// every frame's nodes are identical whatever the order in which frames are deformed.
#include <memory>
#include <string>

#include <vtrecon/mesh/map_boundary_nodes.hpp>
#include <vtrecon/mesh/tet_mesh.hpp>
#include <vtrecon/mesh/tet_quality.hpp>
#include <vtrecon/mesh/trimesh.hpp>
#include <vtrecon/mesh/untangle_tet_mesh.hpp>

namespace vtrecon {

struct TetDeformOptions {
  // chi of the element stiffening (V_mean / V_e)^chi; 0 = the plain harmonic extension. 1 is the usual choice
  // (Tezduyar 1992; Stein et al. 2003 found chi = 1 to 2 effective): small cells stiffer, large ones absorb.
  double stiffening = 1.0;
  // Quality bound: a deformed mesh below it (any inverted element, or a smallest dihedral angle under this many
  // degrees, or a radius-edge ratio over remesh_max_radius_edge) asks for a remesh. 5 degrees is the bound issue 17
  // states for the deforming mesh (half the 10 degrees of the static mesh: ALE solvers tolerate degraded cells as
  // long as none inverts).
  double remesh_min_dihedral_deg = 5.0;
  double remesh_max_radius_edge = 10.0;  // a generous bound: a sliver shows in the dihedral angle first
  // And a tet volume off the frame's surface volume by more than this fraction, and by more than the reference
  // mesh's own error (a coarse reference that starts outside the bound is not remeshed for what remeshing cannot
  // change): the boundary nodes stay on the surface, but the chords between them drift from it as a reference ages.
  // 0.5 % is issue 17's bound. 0 = none.
  double remesh_max_volume_error = 0.005;
  // A frame below the bound is first repaired locally (untangle_tet_mesh.hpp): the nodes around its bad elements
  // move, boundary nodes sliding along the frame's surface, for at most this many sweeps; 0 = no repair (remesh at
  // once). Elements whose four nodes lie on the wall invert when the walls shear (the tongue sliding under the
  // palate) and only sliding can save them; 30 sweeps is untangle_tet_mesh's own default, see there.
  int untangle_sweeps = 30;
};

struct TetDeformResult {
  TetMesh mesh;                    // the reference connectivity with the frame's node positions
  MatrixX3d displacement;          // node positions minus the reference's, mm
  TetQuality quality;
  double surface_volume_mm3 = 0;   // enclosed by the frame's surface
  double volume_error = 0;         // (tet volume - surface volume) / surface volume
  bool below_bound = false;        // the quality bound above is violated: remesh this frame
  std::string bound_reason;        // which part of the bound, with the numbers
  // The local repair, when the extension alone fell below the bound: the bound before it, and what it moved
  // (boundary nodes then sit at other points of the same surface than the reference map's).
  bool untangled = false;
  std::string bound_reason_before_untangle;
  UntangleResult untangle;
};

class TetDeformer {
 public:
  // Prepares the map and factorises the system. InputError for a mesh without tetrahedra or boundary, a surface that
  // is not a 2-manifold, options out of range; RunError when the factorisation fails (a degenerate reference mesh).
  TetDeformer(const TetMesh& reference, const TriMesh& reference_surface, const TetDeformOptions& options = {});
  ~TetDeformer();
  TetDeformer(TetDeformer&&) noexcept;
  TetDeformer& operator=(TetDeformer&&) noexcept;

  // The reference mesh deformed onto `surface`, which must have the reference surface's faces (same F) with new
  // vertex positions. InputError when the face arrays differ.
  TetDeformResult deform(const TriMesh& surface) const;

  const TetMesh& reference() const;
  const BoundaryNodeMap& boundary_map() const;
  const TetDeformOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vtrecon
