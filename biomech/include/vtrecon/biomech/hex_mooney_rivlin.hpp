#pragma once
// Trilinear hexahedron (8 nodes, ANSYS order: bottom face 0-1-2-3, top face 4-5-6-7, node 4 above node 0) with a
// nearly incompressible Mooney-Rivlin material in the Q1/P0 mixed form: the deviatoric energy is integrated with
// 2x2x2 Gauss points, the pressure is one constant per element and is condensed out, so the volumetric energy sees
// only the element's mean dilatation Jbar = v_e / V_e (Simo, Taylor & Pister 1985; equivalent to F-bar for the
// volumetric term). This removes volumetric locking: a constant per-element pressure is what a Q1 displacement
// field can satisfy.
//
// Strain energy per reference volume (lengths in mm, stresses in N/mm^2 = MPa, energies in N mm):
//   W = scale * (c10 (I1bar - 3) + c20 (I1bar - 3)^2) + bulk/2 (Jbar - 1)^2,   I1bar = J^{-2/3} tr(F^T F)
// `scale` is the activation stiffening of the element (1 at rest).
#include <Eigen/Core>
#include <array>

namespace vtrecon {

struct MooneyRivlin {
  double c10 = 1037e-6;   // N/mm^2; ArtiSynth's tongue, 1037 Pa
  double c20 = 486e-6;    // N/mm^2; ArtiSynth's tongue, 486 Pa
  double bulk = 10370e-6; // N/mm^2; ArtiSynth's 10 c10 (raise it for a more incompressible tissue)
};

using HexNodes = Eigen::Matrix<double, 8, 3>;  // row a = node a, mm

// Reference quantities of one element: shape-function gradients dN/dX at the 8 Gauss points and the weights
// w_g det(dX/dxi) (mm^3). Computed once from the rest positions.
struct HexReference {
  std::array<Eigen::Matrix<double, 8, 3>, 8> grad;  // grad[g](a, J) = dN_a/dX_J at Gauss point g, 1/mm
  std::array<double, 8> weight{};                   // mm^3
  double volume = 0;                                // sum of weights, mm^3
  double min_jacobian = 0;                          // smallest det(dX/dxi) over the Gauss points
};

HexReference hex_reference(const HexNodes& rest);

// det(dX/dxi) at the element centre: its sign says whether the node order is right-handed.
double hex_centre_jacobian(const HexNodes& x);

// Current volume of the element (2x2x2 Gauss; exact for a trilinear hexahedron), mm^3.
double hex_volume(const HexReference& ref, const HexNodes& x);

struct HexEnergy {
  double energy = 0;                                  // N mm; +inf when a Gauss point is inverted (J <= 0)
  Eigen::Matrix<double, 24, 1> gradient;              // N, dof 3a+i
  Eigen::Matrix<double, 24, 24> hessian;              // N/mm
  bool inverted = false;
};

// Energy of the element at current positions x; gradient and Hessian when `derivatives` (exact, symmetric).
HexEnergy hex_mooney_rivlin(const HexReference& ref, const HexNodes& x, const MooneyRivlin& m, double scale,
                            bool derivatives);

}  // namespace vtrecon
