#include <vtrecon/biomech/tongue_simulation.hpp>

#include <algorithm>
#include <chrono>
#include <set>

#include <vtrecon/error.hpp>

namespace vtrecon {

struct TongueSimulation::Impl {
  TongueModel model;
  int mandible_index = -1;
  TriMesh mandible_rest;
  TongueSimulationOptions options;
  CondylarAxis axis;
  std::unique_ptr<QuasiStaticSolver> solver;
  std::unique_ptr<RigidContact> contact;
  std::vector<int> fixed_nodes;  // jaw nodes first, then hyoid nodes not already attached to the jaw
  int jaw_count = 0;

  QuasiStaticProblem problem(const TongueState& s);
  NewtonResult solve_once(const TongueState& s, const MatrixX3d& start);
};

QuasiStaticProblem TongueSimulation::Impl::problem(const TongueState& s) {
  if (s.activation.size() != model.muscles.size())
    throw InputError("tongue state: " + std::to_string(s.activation.size()) + " activations, expected " +
                     std::to_string(model.muscles.size()) + " (one per muscle)");
  QuasiStaticProblem p;
  p.rest = model.rest;
  p.hexes = model.hexes;
  p.material = options.material;
  p.element_scale.assign(model.hexes.size(), 0.0);
  for (size_t k = 0; k < model.muscles.size(); ++k) {
    const double a = s.activation[k];
    if (!(a >= 0 && a <= 1))
      throw InputError("tongue state: activation of " + model.muscles[k].name + " is " + std::to_string(a) +
                       ", expected 0..1");
    for (int e : model.muscles[k].elements) p.element_scale[static_cast<size_t>(e)] = std::max(p.element_scale[static_cast<size_t>(e)], a);
    if (a == 0) continue;
    for (const auto& f : model.muscles[k].fibres)
      for (size_t i = 0; i + 1 < f.size(); ++i) {
        LineForce l;
        l.tension = a * model.muscles[k].fibre_tension;
        int u = f[i], v = f[i + 1];
        if (u < 0) std::swap(u, v);
        if (u < 0) continue;  // both ends fixed
        l.a = u;
        if (v >= 0) l.b = v;
        else l.anchor = model.fixed_points[static_cast<size_t>(-1 - v)];
        p.line_forces.push_back(l);
      }
  }
  for (double& e : p.element_scale) e = 1 + (options.max_stiffening - 1) * e;
  const Eigen::Isometry3d jaw = jaw_opening(axis, s.jaw_deg);
  p.fixed_nodes = fixed_nodes;
  p.fixed_positions.resize(static_cast<Eigen::Index>(fixed_nodes.size()), 3);
  for (size_t i = 0; i < fixed_nodes.size(); ++i) {
    const Eigen::Vector3d r = model.rest.row(fixed_nodes[i]).transpose();
    p.fixed_positions.row(static_cast<Eigen::Index>(i)) = (static_cast<int>(i) < jaw_count ? jaw * r : r).transpose();
  }
  if (contact && options.contact) {
    if (mandible_index >= 0) contact->set_pose(mandible_index, jaw);
    RigidContact* c = contact.get();
    p.contact = [c](const MatrixX3d& x) { return c->contacts(x); };
    p.contact_stiffness = options.contact_stiffness;
  }
  return p;
}

NewtonResult TongueSimulation::Impl::solve_once(const TongueState& s, const MatrixX3d& start) {
  return solver->solve(problem(s), start, options.newton);
}

TongueSimulation::TongueSimulation(TongueModel model, std::vector<TriMesh> obstacles, int mandible_index,
                                   const TongueSimulationOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.model = std::move(model);
  s.options = options;
  s.mandible_index = mandible_index;
  if (mandible_index >= 0) {
    s.mandible_rest = obstacles.at(static_cast<size_t>(mandible_index));
    s.axis = estimate_condylar_axis(s.mandible_rest, options.jaw_axis);
  }
  std::set<int> jaw(s.model.jaw_nodes.begin(), s.model.jaw_nodes.end());
  s.fixed_nodes.assign(jaw.begin(), jaw.end());
  s.jaw_count = static_cast<int>(s.fixed_nodes.size());
  std::set<int> hyoid(s.model.hyoid_nodes.begin(), s.model.hyoid_nodes.end());
  for (int n : hyoid)
    if (!jaw.count(n)) s.fixed_nodes.push_back(n);
  s.solver = std::make_unique<QuasiStaticSolver>(s.model.rest, s.model.hexes);
  if (!obstacles.empty() && s.model.surface.num_faces() > 0)
    s.contact = std::make_unique<RigidContact>(std::move(obstacles), s.model.surface, s.model.surface_nodes,
                                               s.model.rest, s.fixed_nodes, options.contact_options);
}
TongueSimulation::~TongueSimulation() = default;
TongueSimulation::TongueSimulation(TongueSimulation&&) noexcept = default;
TongueSimulation& TongueSimulation::operator=(TongueSimulation&&) noexcept = default;

const TongueModel& TongueSimulation::model() const { return impl_->model; }
const CondylarAxis& TongueSimulation::jaw_axis() const { return impl_->axis; }
TongueState TongueSimulation::rest_state() const {
  return {std::vector<double>(impl_->model.muscles.size(), 0.0), 0.0};
}
QuasiStaticProblem TongueSimulation::problem(const TongueState& state) { return impl_->problem(state); }

TriMesh TongueSimulation::mandible(const TongueState& state) const {
  TriMesh m = impl_->mandible_rest;
  const Eigen::Isometry3d t = jaw_opening(impl_->axis, state.jaw_deg);
  for (int v = 0; v < m.num_vertices(); ++v) m.V.row(v) = (t * Eigen::Vector3d(m.V.row(v).transpose())).transpose();
  return m;
}

namespace {

TongueState blend(const TongueState& a, const TongueState& b, double t) {
  TongueState s = b;
  for (size_t k = 0; k < s.activation.size(); ++k) s.activation[k] = (1 - t) * a.activation[k] + t * b.activation[k];
  s.jaw_deg = (1 - t) * a.jaw_deg + t * b.jaw_deg;
  return s;
}

}  // namespace

TongueFrame TongueSimulation::solve(const TongueState& state, const MatrixX3d& start, const TongueState& start_state) {
  const auto t0 = std::chrono::steady_clock::now();
  Impl& s = *impl_;
  TongueFrame f;
  f.newton = s.solve_once(state, start);
  f.newton_iterations = f.newton.iterations;
  // Continuation from the start state when the direct solve fails: 2, 4, 8, ... equal steps.
  for (int steps = 2; !f.newton.converged && steps <= s.options.max_continuation_steps; steps *= 2) {
    MatrixX3d x = start;
    f.continuation_steps = steps;
    for (int k = 1; k <= steps; ++k) {
      f.newton = s.solve_once(blend(start_state, state, static_cast<double>(k) / steps), x);
      f.newton_iterations += f.newton.iterations;
      if (!f.newton.converged) break;
      x = f.newton.positions;
    }
  }
  f.converged = f.newton.converged;
  f.positions = f.newton.positions;
  f.volume = s.solver->volume(f.positions);
  f.rest_volume = s.solver->rest_volume();
  f.jaw = jaw_opening(s.axis, state.jaw_deg);
  if (s.contact) {
    if (s.mandible_index >= 0) s.contact->set_pose(s.mandible_index, f.jaw);
    const std::vector<Contact> c = s.contact->contacts(f.positions);
    f.contacts = static_cast<int>(c.size());
    for (const Contact& k : c) f.max_penetration = std::max(f.max_penetration, k.gap);
  }
  for (size_t k = 0; k < s.model.muscles.size(); ++k) f.muscle_force.push_back(state.activation[k] * s.model.muscles[k].max_force);
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

TongueFrame TongueSimulation::solve(const TongueState& state) { return solve(state, impl_->model.rest, rest_state()); }

}  // namespace vtrecon
