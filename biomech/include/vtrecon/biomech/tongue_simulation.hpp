#pragma once
// One quasi-static frame of the muscle-driven tongue in the Badin scene: muscle activations and a jaw opening in,
// equilibrium node positions (plus diagnostics) out.
//  * material: Mooney-Rivlin, Q1/P0 (hex_mooney_rivlin.hpp); the elements of an active muscle are stiffened
//    linearly with its activation a, by 1 + (max_stiffening - 1) a (thesis: up to 10x at full activation), taking
//    the largest activation among the muscles that contain an element;
//  * muscles: every fibre segment carries tension a * max_force / fibres (ArtiSynth's point-to-point fibres);
//  * boundary: jaw attachment nodes follow the mandible rigidly, hyoid attachment nodes stay (the hyoid is fixed),
//    fibre ends on the styloid points are fixed points;
//  * contact: penalty against maxilla, velum, pharynx and the (moved) mandible (rigid_contact.hpp).
// A frame is solved from a start configuration (e.g. the previous frame); when Newton does not converge from
// there, the frame is re-solved by continuation from the start state in 2, 4, 8 ... equal steps.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include <vtrecon/biomech/jaw_kinematics.hpp>
#include <vtrecon/biomech/quasi_static_solver.hpp>
#include <vtrecon/biomech/rigid_contact.hpp>
#include <vtrecon/biomech/tongue_model.hpp>

namespace vtrecon {

struct TongueSimulationOptions {
  // ArtiSynth's tongue (c10 1037 Pa, c20 486 Pa). Bulk modulus: ArtiSynth uses 10 c10 *and* enforces
  // incompressibility as a constraint; a penalty of 10 c10 alone lets the volume change by several percent (100 c10:
  // -2.8 % under GGP), so the default is 1000 c10 (1.04 MPa, Poisson ratio ~0.4995; at most 0.6 % volume change at
  // full activation), which the Q1/P0 element takes without locking.
  MooneyRivlin material{1037e-6, 486e-6, 1000 * 1037e-6};
  double max_stiffening = 10;             // stiffness factor at full activation (thesis)
  bool contact = true;
  double contact_stiffness = 20;          // N/mm per node: keeps penetration under 0.2 mm for the model's forces
  RigidContactOptions contact_options;
  NewtonOptions newton;
  int max_continuation_steps = 16;        // largest number of continuation steps tried for one frame
  CondylarAxisOptions jaw_axis;
};

struct TongueState {
  std::vector<double> activation;  // per TongueModel::muscles entry, 0..1
  double jaw_deg = 0;              // opening angle, degrees
};

struct TongueFrame {
  MatrixX3d positions;                 // n x 3, mm
  NewtonResult newton;                 // of the last solve (the final continuation step)
  int newton_iterations = 0;           // over all continuation steps
  int continuation_steps = 1;
  bool converged = false;
  double volume = 0, rest_volume = 0;  // mm^3
  double max_penetration = 0;          // mm, largest gap of any tongue surface node inside an obstacle
  int contacts = 0;
  std::vector<double> muscle_force;    // N per muscle: activation * max_force
  Eigen::Isometry3d jaw = Eigen::Isometry3d::Identity();
  double seconds = 0;
};

class TongueSimulation {
 public:
  // obstacles: the rigid articulators in contact (mandible included at `mandible_index`, at rest pose).
  TongueSimulation(TongueModel model, std::vector<TriMesh> obstacles, int mandible_index,
                   const TongueSimulationOptions& options = {});
  ~TongueSimulation();
  TongueSimulation(TongueSimulation&&) noexcept;
  TongueSimulation& operator=(TongueSimulation&&) noexcept;

  // Equilibrium for `state`, starting from `start` (positions of `start_state`, e.g. the previous frame).
  TongueFrame solve(const TongueState& state, const MatrixX3d& start, const TongueState& start_state);
  // From the rest posture at rest state (no activation, jaw closed).
  TongueFrame solve(const TongueState& state);

  const TongueModel& model() const;
  const CondylarAxis& jaw_axis() const;
  TongueState rest_state() const;
  // The mandible at the jaw pose of `state`.
  TriMesh mandible(const TongueState& state) const;
  // The problem (loads, boundary conditions, contact) for a state, for tests and benchmarks.
  QuasiStaticProblem problem(const TongueState& state);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vtrecon
