// vtrecon.Scene: load_scene(path), Scene.from_arrays(...), its articulators as arrays; picklable (as arrays), so
// sweeps can ship in-memory scenes to Dask workers.
#include "convert.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/scene_io.hpp>

namespace vtrecon::python {
namespace {

Eigen::MatrixXd midline_matrix(const Landmarks& l) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(l.midline.size()), 3);
  for (size_t i = 0; i < l.midline.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = l.midline[i].transpose();
  return m;
}

Eigen::Vector3d vec3(const py::handle& h, const std::string& what) {
  const Eigen::VectorXd v = h.cast<Eigen::VectorXd>();
  if (v.size() != 3 || !v.allFinite()) throw InputError(what + ": expected 3 finite numbers (mm)");
  return v;
}

Scene scene_from_arrays(const py::list& articulators, const py::handle& glottis, const py::handle& lips,
                        const py::object& midline, const py::object& reconstruction, const std::string& source) {
  Scene s;
  s.source = source;
  for (size_t k = 0; k < articulators.size(); ++k) {
    const std::string where = "Scene.from_arrays: articulators[" + std::to_string(k) + "]";
    const py::dict a = articulators[k].cast<py::dict>();
    for (const char* key : {"name", "role", "vertices", "faces"})
      if (!a.contains(key)) throw InputError(where + ": missing key '" + key + "'");
    Articulator art;
    art.name = a["name"].cast<std::string>();
    const std::string role = a["role"].cast<std::string>();
    const auto r = role_from_name(role);
    if (!r) throw InputError(where + "/role: unknown role \"" + role + "\"");
    art.role = *r;
    if (a.contains("file")) art.file = a["file"].cast<std::string>();
    art.mesh = mesh_from_arrays(a["vertices"].cast<MatrixX3d>(), a["faces"].cast<MatrixX3i>(), py::none(), where);
    art.mesh.name = art.name;
    s.articulators.push_back(std::move(art));
  }
  s.landmarks.glottis = vec3(glottis, "Scene.from_arrays: glottis");
  s.landmarks.lips = vec3(lips, "Scene.from_arrays: lips");
  if (!midline.is_none()) {
    const Eigen::MatrixXd ml = midline.cast<Eigen::MatrixXd>();
    if (ml.rows() > 0 && ml.cols() != 3) throw InputError("Scene.from_arrays: midline: expected an N x 3 array (mm)");
    for (Eigen::Index i = 0; i < ml.rows(); ++i) s.landmarks.midline.push_back(ml.row(i).transpose());
  }
  if (!reconstruction.is_none()) {
    s.reconstruction = to_json_value(reconstruction, "Scene.from_arrays: reconstruction");
    if (!s.reconstruction.is_object()) throw InputError("Scene.from_arrays: reconstruction: expected a dict");
  }
  return s;
}

py::list articulators_of(const Scene& s) {
  py::list out;
  for (const Articulator& a : s.articulators) {
    py::dict d;
    d["name"] = a.name;
    d["role"] = role_name(a.role);
    d["file"] = a.file.string();
    d["vertices"] = MatrixX3d(a.mesh.V);
    d["faces"] = MatrixX3i(a.mesh.F);
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_scene(py::module_& m) {
  py::class_<Scene>(m, "Scene", "One frame: articulator meshes (mm) with roles, landmarks and the scene's "
                                "reconstruction options (the JSON object of docs/scene.md).")
      .def_static("from_arrays", &scene_from_arrays, py::arg("articulators"), py::arg("glottis"), py::arg("lips"),
                  py::arg("midline") = py::none(), py::arg("reconstruction") = py::none(), py::arg("source") = "",
                  "articulators: list of dicts {name, role, vertices (N x 3, mm), faces (M x 3)}.")
      .def_property_readonly("source", [](const Scene& s) { return s.source.string(); })
      .def_property_readonly("articulators", &articulators_of)
      .def_property_readonly("names", [](const Scene& s) {
        std::vector<std::string> n;
        for (const Articulator& a : s.articulators) n.push_back(a.name);
        return n;
      })
      .def_property_readonly("glottis", [](const Scene& s) { return Eigen::Vector3d(s.landmarks.glottis); })
      .def_property_readonly("lips", [](const Scene& s) { return Eigen::Vector3d(s.landmarks.lips); })
      .def_property_readonly("midline", [](const Scene& s) { return midline_matrix(s.landmarks); })
      .def_property_readonly("reconstruction", [](const Scene& s) { return to_python(s.reconstruction); })
      .def("__repr__", [](const Scene& s) {
        return "<vtrecon.Scene " + s.source.string() + ": " + std::to_string(s.articulators.size()) + " articulators>";
      })
      .def(py::pickle(
          [](const Scene& s) {
            return py::make_tuple(articulators_of(s), Eigen::Vector3d(s.landmarks.glottis),
                                  Eigen::Vector3d(s.landmarks.lips), midline_matrix(s.landmarks),
                                  to_python(s.reconstruction), s.source.string());
          },
          [](const py::tuple& t) {
            return scene_from_arrays(t[0].cast<py::list>(), t[1], t[2], t[3], t[4], t[5].cast<std::string>());
          }));

  m.def("load_scene", [](const std::string& path) { return load_scene(path); }, py::arg("path"),
        "Reads a scene file and its meshes, validated like `vtrecon reconstruct` does.",
        py::call_guard<py::gil_scoped_release>());
}

}  // namespace vtrecon::python
