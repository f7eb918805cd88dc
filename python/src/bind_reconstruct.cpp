// vtrecon.reconstruct(scene, **options) -> vtrecon.Result: the pipeline of `vtrecon reconstruct`, with the GIL
// released while it runs. Options are the keys of the scene's "reconstruction" object (docs/reconstruct.md),
// parsed by the same reconstruct_options_from_json, so names, checks and messages are the CLI's.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "convert.hpp"
#include <vtrecon/cavity/frame_outputs.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/cavity/sections_file_json.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon::python {
namespace {

struct Result {
  FrameResult frame;
  ReconstructOptions options;
  std::vector<std::string> names;
  std::string scene;
  bool certified() const { return frame.certification && frame.certification->certified(); }
  nlohmann::json report() const {
    nlohmann::json r = frame_report_json(frame, options);
    r["scene"] = scene;
    return r;
  }
  nlohmann::json sections_json() const { return sections_file_json(frame.sections, names); }
};

// The scene's options with the keyword arguments on top (top-level keys replace the scene's). The keyword
// arguments are parsed on their own first, so a bad one is reported as such.
ReconstructOptions options_of(const Scene& scene, const nlohmann::json& kwargs) {
  reconstruct_options_from_json(kwargs, "reconstruct() keyword arguments");
  nlohmann::json merged = scene.reconstruction.is_object() ? scene.reconstruction : nlohmann::json::object();
  for (auto it = kwargs.begin(); it != kwargs.end(); ++it) merged[it.key()] = it.value();
  return reconstruct_options_from_json(merged, scene.source.empty() ? "scene" : scene.source.string());
}

// `deadline`: the call's wall-clock limit (ReconstructOptions::deadline), checked after the BVH build too.
Result run(const Scene& scene, const nlohmann::json& kwargs, const Deadline& deadline) {
  Result r;
  r.options = options_of(scene, kwargs);
  r.options.deadline = deadline;
  r.scene = scene.source.string();
  for (const Articulator& a : scene.articulators) r.names.push_back(a.name);
  const auto t0 = std::chrono::steady_clock::now();
  const EmbreeScene bvh = build_scene_bvh(scene);
  const double bvh_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  deadline.check("building the ray-casting BVH");
  r.frame = reconstruct_frame(scene, bvh, r.options);
  r.frame.times.bvh = bvh_seconds;
  return r;
}

py::dict area_function_of(const Result& r) {
  const std::vector<AreaFunctionRow> rows = area_function_rows(r.frame.sections);
  const Eigen::Index n = static_cast<Eigen::Index>(rows.size());
  Eigen::VectorXd s(n), area(n), total(n), perimeter(n);
  Eigen::VectorXi polygons(n), leaked(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const AreaFunctionRow& row = rows[static_cast<size_t>(i)];
    s[i] = row.s_mm, area[i] = row.area_mm2, total[i] = row.total_area_mm2, perimeter[i] = row.perimeter_mm;
    polygons[i] = row.polygons, leaked[i] = row.leaked ? 1 : 0;
  }
  py::dict d;
  d["s_mm"] = s;
  d["area_mm2"] = area;
  d["total_area_mm2"] = total;
  d["polygons"] = polygons;
  d["perimeter_mm"] = perimeter;
  d["leaked"] = leaked;
  return d;
}

// The files `vtrecon reconstruct` writes for the frame itself (no ground truth, pictures or acoustics).
std::vector<std::string> save(const Result& r, const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError(out.string() + ": cannot create the output folder: " + ec.message());
  std::vector<std::string> files = {"sections.json", "area_function.csv", "report.json"};
  write_file_atomic(out / "sections.json", [&](std::ostream& o) { o << r.sections_json().dump(1) << '\n'; });
  write_file_atomic(out / "area_function.csv",
                    [&](std::ostream& o) { o << area_function_csv(area_function_rows(r.frame.sections)); });
  if (r.certified())
    for (const char* f : {"cavity.ply", "cavity.stl", "cavity.vtp", "cavity.obj"}) {
      save_mesh(r.frame.surface, out / f);
      files.push_back(f);
    }
  write_file_atomic(out / "report.json", [&](std::ostream& o) { o << r.report().dump(1) << '\n'; });
  for (std::string& f : files) f = (out / f).string();
  return files;
}

}  // namespace

void bind_reconstruct(py::module_& m) {
  py::class_<Result>(m, "Result", "One reconstructed frame.")
      .def_property_readonly("certified", &Result::certified,
                             "True when the surface passed certification (closed, manifold, outward, no "
                             "self-intersections); `vtrecon reconstruct` writes cavity.* only then.")
      .def_property_readonly("surface", [](const Result& r) { return r.frame.surface; },
                             "The cavity surface (longest stretch), labelled; empty when lofting failed.")
      .def_property_readonly("labels", [](const Result& r) { return Eigen::VectorXi(r.frame.surface.labels); })
      .def_property_readonly("sections", [](const Result& r) { return to_python(r.sections_json()["sections"]); },
                             "One dict per plane, as in sections.json: plane, seed, polygons in 2D and 3D with "
                             "per-edge labels, areas (mm^2), perimeters (mm), diagnostics.")
      .def_property_readonly("area_function", &area_function_of,
                             "numpy arrays s_mm, area_mm2, total_area_mm2, polygons, perimeter_mm, leaked: the "
                             "columns of area_function.csv, unrounded.")
      .def_property_readonly("report", [](const Result& r) { return to_python(r.report()); })
      .def_property_readonly("stretches", [](const Result& r) {
        py::list l;
        for (const Stretch& s : r.frame.stretches) {
          py::dict d;
          d["first_plane"] = s.first_plane;
          d["last_plane"] = s.last_plane;
          d["s_begin_mm"] = s.s_begin;
          d["s_end_mm"] = s.s_end;
          d["certified"] = s.certified();
          d["surface"] = s.surface;
          l.append(d);
        }
        return l;
      })
      .def("save", [](const Result& r, const std::string& out) { return save(r, out); }, py::arg("out"),
           "Writes sections.json, area_function.csv, report.json and (certified) cavity.ply/.stl/.vtp/.obj into "
           "`out` (created), as `vtrecon reconstruct` does; returns the paths.",
           py::call_guard<py::gil_scoped_release>());

  // time_limit_s: wall-clock seconds of the call (0 = none), of which elapsed_s were already spent by the caller
  // (loading the scene); `what` names the frame in the message.
  m.def("_reconstruct",
        [](const Scene& scene, const py::dict& options, double time_limit_s, double elapsed_s, const std::string& what) {
          const nlohmann::json kwargs = to_json_value(options, "reconstruct() keyword arguments");
          const auto start = std::chrono::steady_clock::now() -
                             std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(std::isfinite(elapsed_s) ? elapsed_s : 0.0));
          const Deadline deadline = Deadline::after(time_limit_s, what, start);
          py::gil_scoped_release nogil;
          deadline.check("loading the scene");
          return run(scene, kwargs, deadline);
        },
        py::arg("scene"), py::arg("options"), py::arg("time_limit_s") = 0.0, py::arg("elapsed_s") = 0.0,
        py::arg("what") = "frame");
}

}  // namespace vtrecon::python
