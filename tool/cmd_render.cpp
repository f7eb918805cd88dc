// vtrecon render: off-screen pictures of a scene or of meshes (articulators by role, the cavity, slicing planes),
// or a PNG sequence (+ mp4) of several scenes with one camera. See docs/render.md.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/scene_io.hpp>
#include <vtrecon/viewer_offscreen/load_plane_draws.hpp>
#include <vtrecon/viewer_offscreen/render_scene.hpp>
#include <vtrecon/viewer_offscreen/render_sequence.hpp>

namespace vtrecon::tool {

namespace fs = std::filesystem;

namespace {

struct RenderArgs {
  std::vector<std::string> inputs;
  std::string view = "lateral";
  std::string out;
  std::string size = "1600x1200";
  std::string cavity;
  std::string planes;
  int plane_step = 1;
  std::vector<double> camera;
  bool ortho = false;
  double opacity = 1.0;
  std::vector<std::string> transparent;
  std::vector<std::string> roles;
  double transparent_opacity = 0.35;
  bool cavity_only = false;
  int supersample = 3;
  std::string background = "ffffff";
  std::string sequence;
  bool mp4 = false;
  double fps = 25.0;
  std::string units = "mm";
};

std::string lower_ext(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

void parse_size(const std::string& s, int& w, int& h) {
  char x = 0;
  char rest = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X'))
    throw InputError("--size '" + s + "': expected WIDTHxHEIGHT, e.g. 1600x1200");
  check_image_size(w, h, "--size " + s);
}

Rgb parse_colour(const std::string& s) {
  std::string hex = s;
  if (!hex.empty() && hex[0] == '#') hex = hex.substr(1);
  if (hex.size() != 6 || hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
    throw InputError("--background '" + s + "': expected a hex colour RRGGBB, e.g. ffffff");
  return Rgb::from_hex(static_cast<std::uint32_t>(std::stoul(hex, nullptr, 16)));
}

Units parse_units(const std::string& u) {
  if (u == "cm") return Units::cm;
  if (u == "m") return Units::m;
  return Units::mm;
}

// --role NAME=ROLE pairs, e.g. lips=face (ArtiSynth's lips.obj is the whole face).
std::vector<std::pair<std::string, Role>> parse_roles(const std::vector<std::string>& args) {
  std::vector<std::pair<std::string, Role>> out;
  for (const std::string& a : args) {
    const auto eq = a.find('=');
    const auto role = eq == std::string::npos ? std::nullopt : role_from_name(a.substr(eq + 1));
    if (!role)
      throw InputError("--role '" + a + "': expected NAME=ROLE with ROLE one of tongue, mandible, maxilla, "
                       "hard_palate, velum, pharynx, larynx, epiglottis, lips, face, cheeks, teeth, hyoid, other");
    out.emplace_back(a.substr(0, eq), *role);
  }
  return out;
}

// A scene from a .json scene file, or from mesh files (role from the file name: tongue.obj is a tongue).
Scene load_input(const std::vector<std::string>& inputs, Units units,
                 const std::vector<std::pair<std::string, Role>>& roles) {
  if (inputs.size() == 1 && lower_ext(inputs[0]) == ".json") {
    if (!roles.empty()) throw InputError("--role applies to mesh files; a scene file names its roles itself");
    return load_scene(inputs[0]);
  }
  Scene s;
  for (const std::string& f : inputs) {
    if (lower_ext(f) == ".json")
      throw InputError("render: " + f + " is a scene file; give one scene file, or mesh files only");
    Articulator a;
    a.file = f;
    a.name = fs::path(f).stem().string();
    a.role = role_from_name(a.name).value_or(Role::other);
    for (const auto& [name, role] : roles)
      if (name == a.name) a.role = role;
    a.units = units;
    LoadOptions lo;
    lo.units = units;
    a.mesh = load_mesh(f, lo);
    s.articulators.push_back(std::move(a));
  }
  return s;
}

// --cavity: a mesh file, or a results folder holding one of the names below.
TriMesh load_cavity(const std::string& arg, Units units) {
  fs::path p = arg;
  if (fs::is_directory(p)) {
    const char* names[] = {"cavity.ply", "cavity.obj", "cavity.stl", "surface.ply", "ground_truth_cavity.ply"};
    fs::path found;
    for (const char* n : names)
      if (fs::exists(p / n)) {
        found = p / n;
        break;
      }
    if (found.empty())
      throw InputError("--cavity " + arg +
                       ": folder holds none of cavity.ply, cavity.obj, cavity.stl, surface.ply, "
                       "ground_truth_cavity.ply");
    p = found;
  }
  LoadOptions lo;
  lo.units = units;
  return load_mesh(p, lo);
}

Camera explicit_camera(const std::vector<double>& c) {
  if (c.size() != 10)
    throw InputError("--camera: expected 10 numbers ex,ey,ez,tx,ty,tz,ux,uy,uz,fov_deg (got " +
                     std::to_string(c.size()) + ")");
  Camera cam;
  cam.eye = {c[0], c[1], c[2]};
  cam.target = {c[3], c[4], c[5]};
  cam.up = {c[6], c[7], c[8]};
  cam.fov_deg = c[9];
  check_camera(cam, "--camera");
  return cam;
}

int run_render(const RenderArgs& a) {
  if (a.inputs.empty()) throw InputError("render: give a scene file or mesh files");
  int w = 0, h = 0;
  parse_size(a.size, w, h);
  RenderOptions ro;
  ro.width = w;
  ro.height = h;
  ro.supersample = a.supersample;
  ro.background = parse_colour(a.background);
  const ViewPreset view = parse_view(a.view);
  const Units units = parse_units(a.units);
  SceneStyle style;
  style.articulator_opacity = a.opacity;
  style.articulators = !a.cavity_only;

  if (!a.sequence.empty()) {
    std::vector<Scene> frames;
    for (const std::string& f : a.inputs) {
      if (lower_ext(f) != ".json") throw InputError("render --sequence: " + f + " is not a scene file (.json)");
      frames.push_back(load_scene(f));
    }
    SequenceOptions so;
    so.out_dir = a.sequence;
    so.view = view;
    so.orthographic = a.ortho;
    so.render = ro;
    so.style = style;
    so.mp4 = a.mp4;
    so.fps = a.fps;
    if (!a.camera.empty()) so.camera = explicit_camera(a.camera);
    const SequenceResult r = render_sequence(frames, {}, so);
    std::printf("wrote %zu frames %s .. %s (%.3f s per frame)\n", r.frames.size(), r.frames.front().c_str(),
                r.frames.back().filename().c_str(), r.seconds_per_frame);
    if (r.mp4) std::printf("wrote %s\n", r.mp4->c_str());
    if (!r.mp4_message.empty()) spdlog::warn("{}", r.mp4_message);
    return 0;
  }

  if (a.out.empty()) throw InputError("render: --out FILE.png is required (or --sequence DIR)");
  if (lower_ext(a.out) != ".png") throw InputError("render --out " + a.out + ": expected a file name ending in .png");
  {  // fail before the slow part when the output cannot be written
    const fs::path dir = fs::path(a.out).has_parent_path() ? fs::path(a.out).parent_path() : fs::path(".");
    if (!fs::is_directory(dir)) throw InputError("render --out " + a.out + ": folder " + dir.string() + " does not exist");
  }
  Scene scene = load_input(a.inputs, units, parse_roles(a.roles));
  std::unique_ptr<TriMesh> cavity;
  if (!a.cavity.empty()) cavity = std::make_unique<TriMesh>(load_cavity(a.cavity, units));
  for (const std::string& t : a.transparent) {
    bool hit = false;
    for (const Articulator& art : scene.articulators) hit |= art.name == t || role_name(art.role) == t;
    if (!hit) throw InputError("render --transparent " + t + ": no articulator of that name or role in the scene");
  }
  RenderInput in = scene_render_input(scene, cavity.get(), {}, {}, style);
  if (style.articulators)
    for (std::size_t i = 0; i < scene.articulators.size(); ++i) {
      const Articulator& art = scene.articulators[i];
      for (const std::string& t : a.transparent)
        if (art.name == t || role_name(art.role) == t) in.meshes[i].opacity = a.transparent_opacity;
    }
  const Eigen::AlignedBox3d box = scene_bounds(scene, cavity.get());
  if (!a.planes.empty()) {
    if (a.plane_step < 1) throw InputError("--plane-step must be >= 1");
    PlaneFileOptions po;
    po.step = a.plane_step;
    po.default_half_mm = box.isEmpty() ? 20.0 : 0.2 * box.sizes().norm();
    in.planes = load_plane_draws(a.planes, po, "--planes");
  }
  const Camera cam = a.camera.empty() ? fit_camera(view, box, anatomical_frame(scene.landmarks),
                                                   static_cast<double>(w) / h, a.ortho)
                                      : explicit_camera(a.camera);
  const RenderResult r = render_meshes(in, cam, ro);
  write_png(r.image, a.out);
  spdlog::info("{}: {} triangles, {}x{} (supersampling {}x), {}, {:.2f} s", a.out, r.triangles, w, h,
               r.supersample_used, r.renderer, r.seconds);
  std::printf("wrote %s (%dx%d, view %s)\n", a.out.c_str(), w, h,
              a.camera.empty() ? view_name(view).c_str() : "explicit camera");
  return 0;
}

}  // namespace

void register_render(CLI::App& app, Action& action) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* c = app.add_subcommand("render", "Render a scene or meshes off-screen to PNG (or a PNG sequence)");
  c->add_option("inputs", a->inputs, "SCENE.json, or mesh files (role from the file name, e.g. tongue.obj)")
      ->required();
  c->add_option("--view", a->view, "lateral, frontal, superior, posterior or oblique (default lateral)");
  c->add_option("--out", a->out, "Output PNG file");
  c->add_option("--size", a->size, "Image size WIDTHxHEIGHT (default 1600x1200, at most 8192 per side)");
  c->add_option("--cavity", a->cavity, "Cavity surface: a mesh file or a results folder (cavity.ply, ...)");
  c->add_option("--planes", a->planes, "Slicing planes (JSON; a phantom ground_truth.json works)");
  c->add_option("--plane-step", a->plane_step, "Draw every Nth plane of --planes (default 1)");
  c->add_option("--camera", a->camera, "Explicit camera ex,ey,ez,tx,ty,tz,ux,uy,uz,fov_deg (mm, degrees)")
      ->delimiter(',');
  c->add_flag("--ortho", a->ortho, "Orthographic projection (preset views)");
  c->add_option("--opacity", a->opacity, "Opacity of every articulator, 0..1 (default 1)")
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--transparent", a->transparent, "Articulators (name or role) drawn see-through (repeatable)");
  c->add_option("--transparent-opacity", a->transparent_opacity, "Opacity used by --transparent (default 0.35)")
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--role", a->roles, "Mesh files: NAME=ROLE overrides the role from the file name (repeatable)");
  c->add_flag("--cavity-only", a->cavity_only, "Draw the cavity without the articulators");
  c->add_option("--supersample", a->supersample, "Antialiasing: render at k times the size (1..8, default 3)")
      ->check(CLI::Range(1, 8));
  c->add_option("--background", a->background, "Background colour RRGGBB (default ffffff)");
  c->add_option("--sequence", a->sequence, "Render each scene file as one frame into this folder");
  c->add_flag("--mp4", a->mp4, "With --sequence: also assemble an mp4 with ffmpeg (when installed)");
  c->add_option("--fps", a->fps, "Frames per second of the sequence (time stamps, mp4; default 25)");
  c->add_option("--units", a->units, "Units of mesh files given directly (mm, cm, m; default mm)")
      ->check(CLI::IsMember({"mm", "cm", "m"}));
  c->footer("Examples:\n  vtrecon render meshes/phantom_default/scene.json --view lateral --out /tmp/lateral.png\n  vtrecon render /tmp/seq/frame_*/scene.json --sequence /tmp/seq/png --mp4");
  c->callback([a, &action] { action = [a] { return run_render(*a); }; });
}

}  // namespace vtrecon::tool
