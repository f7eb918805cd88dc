// vtrecon phantom: writes a phantom scene with a known cavity (see docs/phantom.md).
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "progress.hpp"
#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/geom/rigid_transform.hpp>
#include <vtrecon/mesh/sequence_io.hpp>

namespace vtrecon::tool {

namespace {

struct PhantomArgs {
  std::string out, vowel, areafunction, from, to, branches = "none", units = "mm", rotate, translate;
  std::vector<std::string> seams;
  int frames = 0;
  double frame_interval = 0.01;  // s between sequence frames
  double plane_spacing = 2.0;    // mm: sets the fixed plane count of the sequence's reconstruction
  double gap = 0, overlap = 0, tissue = 10, bend_radius = 0, resolution = 1, noise = 0;
  unsigned seed = 1;
  bool list_seams = false;
  // defects (docs/phantom.md "Defects of real models")
  std::string defects, gap_mm = "2,4,8", gap_seams = "tongue-pharynx_left,palate-mandible_left,pharynx-velum";
  std::string open_sheet = "pharynx", nonmanifold = "velum";
  double patch_length = 30, patch_width = 15, patch_s = 0, patch_angle = 330, seam_angle = 20, slit = 1.5, hole = 4;
  int fins = 6;
};

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<double> parse_numbers(const std::string& text, const char* option) {
  std::vector<double> v;
  for (const auto& item : split_list(text)) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(std::string(option) + ": expected comma-separated numbers (mm), found \"" + text + "\"");
    }
  }
  return v;
}

PhantomDefects defects_from(const PhantomArgs& a) {
  PhantomDefects d;
  for (const auto& name : split_list(a.defects)) {
    if (name == "wall_patch") d.wall_patch = true;
    else if (name == "gap") d.gap = true;
    else if (name == "seam") d.seam = true;
    else if (name == "vestibule") d.vestibule = true;
    else if (name == "open_sheet") d.open_sheet = a.open_sheet;
    else if (name == "nonmanifold") d.nonmanifold = a.nonmanifold;
    else
      throw InputError("phantom: --defect: unknown defect \"" + name +
                       "\"; expected wall_patch, gap, seam, vestibule, open_sheet or nonmanifold");
  }
  d.wall_patch_length_mm = a.patch_length;
  d.wall_patch_width_mm = a.patch_width;
  d.wall_patch_s_mm = a.patch_s;
  d.wall_patch_angle_deg = a.patch_angle;
  d.gap_widths_mm = parse_numbers(a.gap_mm, "--gap-mm");
  d.gap_seams = split_list(a.gap_seams);
  d.seam_angle_deg = a.seam_angle;
  d.vestibule_slit_mm = a.slit;
  d.hole_mm = a.hole;
  d.fins = a.fins;
  return d;
}

// A preset name or a CSV path.
AreaFunctionMm shape_from(const std::string& s, const char* option) {
  if (s.find('/') != std::string::npos || s.find(".csv") != std::string::npos) return load_area_function_csv(s);
  try {
    return area_function_preset(s);
  } catch (const InputError& e) {
    throw InputError(std::string(option) + ": " + e.what());
  }
}

Eigen::Vector3d parse_triple(const std::string& text, const char* option) {
  std::stringstream ss(text);
  std::string item;
  std::vector<double> v;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(std::string(option) + ": expected three comma-separated numbers, found \"" + text + "\"");
    }
  }
  if (v.size() != 3) throw InputError(std::string(option) + ": expected three comma-separated numbers, found \"" + text + "\"");
  return {v[0], v[1], v[2]};
}

// --seam NAME=gap:MM or NAME=overlap:MM.
SeamSetting parse_seam(const std::string& s) {
  const auto eq = s.find('='), colon = s.find(':');
  if (eq == std::string::npos || colon == std::string::npos || colon < eq)
    throw InputError("phantom: --seam expects NAME=gap:MM or NAME=overlap:MM, found \"" + s + "\"");
  SeamSetting st;
  st.seam = s.substr(0, eq);
  st.kind = s.substr(eq + 1, colon - eq - 1);
  try {
    size_t used = 0;
    const std::string num = s.substr(colon + 1);
    st.value_mm = std::stod(num, &used);
    if (used != num.size()) throw std::invalid_argument(num);
  } catch (const std::exception&) {
    throw InputError("phantom: --seam " + s + ": the value is not a number");
  }
  return st;
}

// --rotate (degrees, applied x, then y, then z) and --translate (mm).
Eigen::Matrix4d placement_from(const PhantomArgs& a) {
  const Eigen::Vector3d rotate = a.rotate.empty() ? Eigen::Vector3d::Zero() : parse_triple(a.rotate, "--rotate");
  const Eigen::Vector3d translate =
      a.translate.empty() ? Eigen::Vector3d::Zero() : parse_triple(a.translate, "--translate");
  return rigid_transform(rotate, translate);
}

// Everything but the shape (area function or sequence end shapes).
PhantomOptions phantom_options(const PhantomArgs& a) {
  PhantomOptions o;
  o.gap_mm = a.gap;
  o.overlap_mm = a.overlap;
  o.tissue_mm = a.tissue;
  o.bend_radius_mm = a.bend_radius;
  o.resolution = a.resolution;
  o.noise_mm = a.noise;
  o.seed = a.seed;
  o.defects = defects_from(a);
  if (a.branches == "all")
    o.branches = phantom_branch_names();
  else if (a.branches != "none" && !a.branches.empty()) {
    std::stringstream ss(a.branches);
    std::string b;
    while (std::getline(ss, b, ',')) o.branches.push_back(b);
  }
  for (const auto& s : a.seams) o.seams.push_back(parse_seam(s));
  o.placement = placement_from(a);
  return o;
}

Units units_from(const std::string& units) {
  if (units == "cm") return Units::cm;
  if (units == "m") return Units::m;
  return Units::mm;
}

// --from SHAPE --to SHAPE --frames N: OUT/frame_NNN/ and OUT/sequence.json.
int write_phantom_sequence(const PhantomArgs& a, const PhantomOptions& o, Units units) {
  if (a.from.empty() || a.to.empty() || a.frames < 2)
    throw InputError("phantom: a sequence needs --from SHAPE --to SHAPE --frames N (N >= 2)");
  if (!a.vowel.empty() || !a.areafunction.empty())
    throw InputError("phantom: --vowel/--areafunction cannot be combined with --from/--to");
  const AreaFunctionMm from = shape_from(a.from, "--from"), to = shape_from(a.to, "--to");
  if (!o.branches.empty())
    spdlog::warn("phantom: side branches are cut with booleans, so articulator connectivity varies across frames");
  if (!(a.frame_interval > 0) || !(a.plane_spacing > 0))
    throw InputError("phantom: --frame-interval and --plane-spacing must be > 0");
  ProgressBar bar("phantom sequence");
  const auto t0 = std::chrono::steady_clock::now();
  SequenceDescription seq;  // sequence.json beside the frames, for `vtrecon sequence`
  seq.name = "phantom " + a.from + " -> " + a.to;
  make_phantom_sequence(o, from, to, a.frames, [&](int k, const PhantomResult& r) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d", k);
    write_phantom(r, o, std::filesystem::path(a.out) / name, units);
    seq.frames.push_back({k * a.frame_interval, std::filesystem::path(a.out) / name / "scene.json", {}, {}});
    // Tube loft with one plane count for all frames (from frame 0's length): identical surface connectivity.
    if (k == 0)
      seq.reconstruction = {{"loft", "tube"},
                            {"planes", static_cast<int>(std::lround(r.midline.length() / a.plane_spacing)) + 1}};
    bar.update(static_cast<double>(k + 1) / a.frames);
    spdlog::debug("frame {}: cavity volume {:.1f} mm^3", k, r.cavity_volume_mesh_mm3);
  });
  bar.finish();
  save_sequence(seq, std::filesystem::path(a.out) / "sequence.json");
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "wrote " << a.frames << " frames (" << a.from << " -> " << a.to << ") to " << a.out << " in " << sec
            << " s\n";
  return 0;
}

// One phantom of --vowel or --areafunction (default the bundled /a/).
int write_single_phantom(const PhantomArgs& a, PhantomOptions& o, Units units) {
  if (!a.vowel.empty() && !a.areafunction.empty())
    throw InputError("phantom: give either --vowel or --areafunction, not both");
  o.area_function = !a.areafunction.empty() ? load_area_function_csv(a.areafunction)
                                            : area_function_preset(a.vowel.empty() ? "a" : a.vowel);
  ProgressBar bar("phantom");
  PhantomResult r = make_phantom(o, [&](double f) { bar.update(f); });
  write_phantom(r, o, a.out, units);
  bar.finish();
  std::cout << "phantom " << r.area_function.name << ": " << r.scene.articulators.size() << " articulators, "
            << r.branches.size() << " side branches, length " << r.midline.length() << " mm\n";
  for (const auto& art : r.scene.articulators)
    std::cout << "  " << art.name << ": " << art.mesh.num_faces() << " triangles\n";
  std::cout << "  cavity: " << r.cavity.num_faces() << " triangles, volume " << r.cavity_volume_mesh_mm3
            << " mm^3 (expected " << r.cavity_volume_expected_mm3 << ")\n";
  for (const auto& d : r.defects.applied) std::cout << "  defect: " << d << "\n";
  std::cout << "generated in " << r.seconds << " s; wrote " << (std::filesystem::path(a.out) / "scene.json").string()
            << "\n";
  return 0;
}

int run_phantom(const PhantomArgs& a) {
  if (a.list_seams) {
    for (const auto& [name, kind] : phantom_seam_names()) std::cout << name << "  (default: " << kind << ")\n";
    return 0;
  }
  if (a.out.empty()) throw InputError("phantom: --out DIR is required");
  PhantomOptions o = phantom_options(a);
  const Units units = units_from(a.units);
  const bool sequence = !a.from.empty() || !a.to.empty() || a.frames > 0;
  return sequence ? write_phantom_sequence(a, o, units) : write_single_phantom(a, o, units);
}

}  // namespace

void register_phantom(CLI::App& app, Action& action) {
  auto a = std::make_shared<PhantomArgs>();
  CLI::App* c = app.add_subcommand("phantom", "Write a phantom scene with a known ground-truth cavity");
  c->add_option("--out", a->out, "Output folder (scene.json, one PLY per articulator, ground truth)");
  c->add_option("--vowel", a->vowel, "Bundled area function: a, i or u (default a)");
  c->add_option("--areafunction", a->areafunction, "Area-function CSV (x_cm_from_glottis,area_cm2)");
  c->add_option("--from", a->from, "Sequence: first shape (preset name or CSV)");
  c->add_option("--to", a->to, "Sequence: last shape (preset name or CSV)");
  c->add_option("--frames", a->frames, "Sequence: number of frames (>= 2), written to OUT/frame_NNN/ with OUT/sequence.json");
  c->add_option("--frame-interval", a->frame_interval, "Sequence: seconds between frames")->capture_default_str();
  c->add_option("--plane-spacing", a->plane_spacing,
                "Sequence: mm between slicing planes of frame 0, fixing the plane count of every frame")
      ->capture_default_str();
  c->add_option("--branches", a->branches, "Side branches: none, all, or a list of piriform,vallecula,sublingual,interdental");
  c->add_option("--gap", a->gap, "Slit width (mm) at every seam of kind gap");
  c->add_option("--overlap", a->overlap, "Penetration depth (mm) at every seam of kind overlap");
  c->add_option("--seam", a->seams, "Per-seam defect NAME=gap:MM or NAME=overlap:MM (repeatable; see --list-seams)");
  c->add_flag("--list-seams", a->list_seams, "List the seams and their default kinds, then exit");
  c->add_option("--tissue", a->tissue, "Tissue thickness around the cavity, mm (8..30)");
  c->add_option("--bend-radius", a->bend_radius, "Radius of the pharynx-mouth bend, mm (0 = automatic)");
  c->add_option("--resolution", a->resolution, "Sampling density factor of every mesh (0.25..8)");
  c->add_option("--noise", a->noise, "Surface noise on non-wall vertices, mm (0..0.3)");
  c->add_option("--seed", a->seed, "Seed of the noise");
  c->add_option("--rotate", a->rotate, "Global rotation rx,ry,rz in degrees (applied x, then y, then z)");
  c->add_option("--translate", a->translate, "Global translation x,y,z in mm");
  c->add_option("--units", a->units, "Units of the written meshes")->check(CLI::IsMember({"mm", "cm", "m"}));
  c->add_option("--defect", a->defects,
                "Defects of real models, comma-separated: wall_patch, gap, seam, vestibule, open_sheet, nonmanifold "
                "(the ground-truth cavity stays the designed one)");
  c->add_option("--wall-patch-length", a->patch_length, "wall_patch: length along the midline, mm")->capture_default_str();
  c->add_option("--wall-patch-width", a->patch_width, "wall_patch: width, arc length on the wall, mm")->capture_default_str();
  c->add_option("--wall-patch-s", a->patch_s, "wall_patch: centre along the midline, mm (0 = middle of the pharynx)");
  c->add_option("--wall-patch-angle", a->patch_angle, "wall_patch: centre angle in the section, deg (0 = left lateral)")
      ->capture_default_str();
  c->add_option("--gap-mm", a->gap_mm, "gap: slit widths, mm, one per --gap-seams entry")->capture_default_str();
  c->add_option("--gap-seams", a->gap_seams, "gap: the seams that get them (see --list-seams)")->capture_default_str();
  c->add_option("--seam-angle", a->seam_angle, "seam: angle of the larynx seam to the section planes, deg (5..45)")
      ->capture_default_str();
  c->add_option("--slit-mm", a->slit, "vestibule: width of the slit to the pocket, mm")->capture_default_str();
  c->add_option("--open-sheet-articulator", a->open_sheet, "open_sheet: the articulator given as a sheet")
      ->capture_default_str();
  c->add_option("--nonmanifold-articulator", a->nonmanifold, "nonmanifold: the articulator with a hole and fins")
      ->capture_default_str();
  c->add_option("--hole-mm", a->hole, "nonmanifold: side of the hole in the wall, mm")->capture_default_str();
  c->add_option("--fins", a->fins, "nonmanifold: number of non-manifold edges (fin triangles)")->capture_default_str();
  c->footer(
      "Examples:\n"
      "  vtrecon phantom --branches all --gap 0.5 --overlap 1.0 --out meshes/phantom_default\n"
      "  vtrecon phantom --vowel i --gap 0.5 --overlap 1.0 --defect wall_patch --out results/phantom_wall_patch\n"
      "  vtrecon phantom --from a --to i --frames 30 --out results/phantom_a_to_i");
  c->callback([&action, a]() { action = [a]() { return run_phantom(*a); }; });
}

}  // namespace vtrecon::tool
