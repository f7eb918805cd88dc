#include <vtrecon/biomech/simulate_sequence.hpp>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/scene_io.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const Articulator* find_role(const Scene& s, Role r) {
  for (const Articulator& a : s.articulators)
    if (a.role == r) return &a;
  return nullptr;
}

std::vector<double> frame_times(const std::vector<Keyframe>& k, int frames) {
  std::vector<double> t;
  if (frames <= 0) {
    for (const Keyframe& f : k) t.push_back(f.time_s);
    return t;
  }
  const double a = k.front().time_s, b = k.back().time_s;
  for (int i = 0; i < frames; ++i) t.push_back(frames == 1 ? b : a + (b - a) * i / (frames - 1));
  return t;
}

json frame_record(int index, double time, const TongueState& s, const TongueFrame& f, const TongueModel& m) {
  json mf = json::object(), act = json::object();
  for (size_t k = 0; k < m.muscles.size(); ++k) {
    if (s.activation[k] > 0) act[m.muscles[k].name] = s.activation[k];
    if (f.muscle_force[k] > 0) mf[m.muscles[k].name] = f.muscle_force[k];
  }
  return {{"index", index}, {"time_s", time}, {"jaw_deg", s.jaw_deg}, {"activations", act},
          {"converged", f.converged}, {"newton_iterations", f.newton_iterations},
          {"continuation_steps", f.continuation_steps}, {"residual_N", f.newton.residual},
          {"initial_residual_N", f.newton.initial_residual}, {"reference_residual_N", f.newton.reference_residual},
          {"tolerance_N", f.newton.tolerance},
          {"volume_mm3", f.volume}, {"rest_volume_mm3", f.rest_volume},
          {"volume_change_percent", 100 * (f.volume / f.rest_volume - 1)},
          {"max_penetration_mm", f.max_penetration}, {"contacts", f.contacts}, {"muscle_forces_N", mf},
          {"solve_s", f.seconds}};
}

void write_json(const fs::path& file, const json& j) {
  write_file_atomic(file, [&](std::ostream& o) { o << j.dump(2) << '\n'; });
}

}  // namespace

SimulateSummary simulate_sequence(const SimulationConfig& cfg, const fs::path& out, const SimulateOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  Scene scene = load_scene(cfg.scene);
  const Articulator* tongue = find_role(scene, Role::tongue);
  const Articulator* mandible = find_role(scene, Role::mandible);
  if (!tongue || !mandible)
    throw InputError(cfg.scene.string() + ": the scene needs a tongue and a mandible articulator for simulate");
  TongueModelFiles files;
  files.directory = cfg.fem_dir;
  files.surface = tongue->file;
  TongueModel model = load_tongue_model(files);
  std::vector<TriMesh> obstacles{mandible->mesh};
  for (Role r : {Role::maxilla, Role::velum, Role::pharynx})
    if (const Articulator* a = find_role(scene, r)) obstacles.push_back(a->mesh);
  std::vector<double> key_times;
  std::vector<TongueState> key_states;
  for (const Keyframe& k : cfg.keyframes) {
    key_times.push_back(k.time_s);
    key_states.push_back(resolve_keyframe(cfg, k, model));
  }
  TongueSimulation sim(std::move(model), std::move(obstacles), 0, cfg.options);
  SimulateSummary sum;
  const CondylarAxis& ax = sim.jaw_axis();
  for (int i = 0; i < 3; ++i) sum.jaw_axis_point[i] = ax.point[i], sum.jaw_axis_direction[i] = ax.direction[i];

  std::error_code ec;
  fs::create_directories(out / "frames", ec);
  if (ec) throw RunError(out.string() + ": cannot create the output folder: " + ec.message());
  const std::vector<double> times = frame_times(cfg.keyframes, opt.frames);
  json seq = {{"frames", json::array()}}, simj = {{"frames", json::array()}};
  simj["jaw_axis"] = {{"point_mm", {ax.point.x(), ax.point.y(), ax.point.z()}},
                      {"direction", {ax.direction.x(), ax.direction.y(), ax.direction.z()}},
                      {"left_condyle_mm", {ax.left.x(), ax.left.y(), ax.left.z()}},
                      {"right_condyle_mm", {ax.right.x(), ax.right.y(), ax.right.z()}}};
  MatrixX3d prev = sim.model().rest;
  TongueState prev_state = sim.rest_state();
  for (size_t i = 0; i < times.size(); ++i) {
    const TongueState s = interpolate_keyframes(key_times, key_states, times[i]);
    const TongueFrame f = sim.solve(s, prev, prev_state);
    if (f.converged) prev = f.positions, prev_state = s;
    char name[16];
    std::snprintf(name, sizeof name, "%04zu", i);
    const fs::path dir = out / "frames" / name;
    fs::create_directories(dir, ec);
    TriMesh t = tongue_surface(sim.model(), f.positions), m = sim.mandible(s);
    t.name = "tongue";
    m.name = "mandible";
    save_mesh(t, dir / "tongue.obj");
    save_mesh(m, dir / "mandible.obj");
    Scene fs_ = scene;
    for (Articulator& a : fs_.articulators) {
      if (&a - fs_.articulators.data() == tongue - scene.articulators.data()) a.file = dir / "tongue.obj";
      else if (&a - fs_.articulators.data() == mandible - scene.articulators.data()) a.file = dir / "mandible.obj";
      else continue;
      a.units = Units::mm;
      a.transform.setIdentity();
    }
    save_scene(fs_, dir / "scene.json");
    seq["frames"].push_back({{"index", i}, {"time_s", times[i]}, {"scene", "frames/" + std::string(name) + "/scene.json"}});
    simj["frames"].push_back(frame_record(static_cast<int>(i), times[i], s, f, sim.model()));
    ++sum.frames;
    sum.converged += f.converged ? 1 : 0;
    sum.max_penetration_mm = std::max(sum.max_penetration_mm, f.max_penetration);
    sum.max_volume_change_percent = std::max(sum.max_volume_change_percent, std::abs(100 * (f.volume / f.rest_volume - 1)));
    if (opt.progress) opt.progress(static_cast<double>(i + 1) / static_cast<double>(times.size()));
  }
  write_json(out / "sequence.json", seq);
  write_json(out / "simulation.json", simj);
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace vtrecon
