#pragma once
// The radiation domain of the 3D Helmholtz solver's `radiation` outlet: the cavity mesh joined at its lips
// (`outlet` faces) to a half-ball in front of an infinite rigid baffle. The baffle is the plane fitted through the
// outlet; the half-ball has radius R about the outlet's centroid and is closed by a hemisphere on which the solver
// applies a Bayliss-Turkel absorbing boundary condition (helmholtz_solver.hpp).
//
// Free field (RadiationDomainOptions::baffle = false): the baffle annulus is no wall but the interface with a
// second sweep behind it, onto the back of the sphere around a thin pipe continuing the lip rim (see the option).
//
// Meshing (conforming: the outlet's own nodes are the first layer of the radiation domain, no Steiner points):
//  1. The baffle disk of radius R is triangulated: the outlet's triangles, then rings between the outlet rim and
//     the circle of radius R (the rim morphed radially into the circle; spacing growing geometrically from one rim
//     edge up to max_spacing), zipped by polar angle. The outlet rim must be one loop, star-shaped about the centroid.
//  2. The disk is swept onto the hemisphere: a disk point at polar (rho, phi) goes to the sphere point at polar
//     angle theta = (pi/2) rho / R (equal-angle map, so the circle of radius R stays put). Intermediate layers
//     interpolate linearly between the two, graded like the rings (first layer one mean outlet edge thick).
//  3. Each disk triangle x layer is a prism cut into 3 tetrahedra by the global-index rule (neighbours agree on
//     the quad diagonals); at the rim circle the prisms collapse (its nodes are shared by every layer) and the
//     flat tetrahedra are dropped.
// Units: the TetMesh is in mm like the cavity; the options below are in m or relative.
#include <Eigen/Core>

#include <vtrecon/acoustics/acoustic_mesh.hpp>
#include <vtrecon/mesh/tet_mesh.hpp>

namespace vtrecon::acoustics {

struct RadiationDomainOptions {
  double radius = 0.0;           // m, the hemisphere's radius R; 0: radius_factor x the outlet's equivalent radius
  double radius_factor = 4.0;    // R = 4 a_eq: below 4 kHz the field on the hemisphere is monopole-like, which
                                 // the ABC absorbs; docs/acoustics3d.md's radius table moves F1-F3 < 0.1 % from
                                 // 2 a to 6 a, so 4 a is a margin at ~2x the cost of 2 a
  double ring_growth = 1.25;     // ratio of successive baffle ring spacings (1.25: cells stay near-isotropic while
                                 // growing from the outlet's edge length to R)
  double layer_growth = 1.25;    // ratio of successive layer thicknesses towards the hemisphere, same reason
  int min_ring_nodes = 24;       // nodes per baffle ring at least (every 15 degrees; more if max_spacing asks)
  double max_spacing = 0.01;     // m, largest ring spacing, layer thickness and rim spacing: 10 mm keeps 7
                                 // quadratic nodes per wavelength at 10 kHz (2 c / (6 f) = 11.7 mm), and more
                                 // than 6 linear ones below 5.8 kHz, so the outgoing wave is resolved to R
  double planarity_tolerance = 0.05;  // max outlet node distance from its fitted plane, x a_eq (else InputError)
  // true: a half-ball in front of an infinite rigid baffle (flanged end, 0.82 a); false: free field (unflanged,
  // 0.61 a): a whole ball about the outlet centre, the half behind the lip plane meshed around the outside of a
  // thin rigid pipe that continues the lip rim straight back along -n (exact for a straight tube; for a head, the
  // textbook unflanged-pipe idealisation). Default baffled: the thesis' and the 1D piston model's condition.
  bool baffle = true;
};

struct RadiationDomain {
  TetMesh mesh;                 // cavity tetrahedra first, then the radiation domain's; mm
  int cavity_tets = 0;          // mesh.T rows [0, cavity_tets) are the cavity's
  Eigen::Vector3d centre;       // mm, outlet centroid (the hemisphere's centre)
  Eigen::Vector3d normal;       // unit, outlet normal out of the cavity (into the half-space)
  double radius = 0;            // m, hemisphere radius R
  double outlet_radius = 0;     // m, equivalent radius sqrt(A_out / pi)
  int rings = 0, layers = 0;    // baffle rings beyond the outlet rim, layers between baffle and hemisphere
  int baffle_faces = 0, far_faces = 0, radiation_tets = 0;
  bool baffle = true;           // false: free field (RadiationDomainOptions::baffle)
};

// Throws InputError (one line) when the outlet is not a single planar star-shaped patch, R is not larger than the
// outlet, or an option is out of range; RunError when the sweep produced an inverted tetrahedron.
// Boundary labels: the outlet faces stay (label outlet; now interior, the lips' interface), the baffle annulus
// gets radiation_baffle_label and the hemisphere radiation_far_label (acoustic_mesh.hpp).
RadiationDomain build_radiation_domain(const TetMesh& cavity, const RadiationDomainOptions& options = {});

// build_radiation_domain + make_acoustic_mesh, with the AcousticMesh's radiation fields set (and, for quadratic
// elements, the hemisphere's mid-edge nodes moved onto the sphere).
AcousticMesh make_radiation_acoustic_mesh(const TetMesh& cavity, const RadiationDomainOptions& radiation,
                                          const AcousticMeshOptions& mesh_options, RadiationDomain* info = nullptr);

}  // namespace vtrecon::acoustics
