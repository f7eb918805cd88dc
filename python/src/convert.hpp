#pragma once
// Conversions at the Python edge: JSON <-> Python objects (through Python's json module, so every value keeps its
// type), numpy <-> TriMesh, and Python keyword arguments -> a JSON object.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <string>

#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon::python {

namespace py = pybind11;

inline py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// `what` names the argument in the InputError raised for something JSON cannot hold.
nlohmann::json to_json_value(const py::handle& value, const std::string& what);

// vertices N x 3 (float64), faces M x 3 (int32), labels M (int32) or None; InputError when shapes disagree.
TriMesh mesh_from_arrays(const MatrixX3d& vertices, const MatrixX3i& faces, const py::object& labels,
                         const std::string& what);

void bind_mesh(py::module_& m);
void bind_scene(py::module_& m);
void bind_reconstruct(py::module_& m);
void bind_volume(py::module_& m);
void bind_acoustics(py::module_& m);
void bind_render(py::module_& m);
void bind_phantom(py::module_& m);

}  // namespace vtrecon::python
