// The native part of the `vtrecon` Python package (python/vtrecon/__init__.py re-exports it). Errors become
// vtrecon.InputError (a ValueError) and vtrecon.RunError (a RuntimeError) with the CLI's one-line messages.
#include <pybind11/pybind11.h>

#include "convert.hpp"
#include <vtrecon/error.hpp>

namespace vtrecon::python {

nlohmann::json to_json_value(const py::handle& value, const std::string& what) {
  try {
    const std::string text = py::module_::import("json").attr("dumps")(value).cast<std::string>();
    return nlohmann::json::parse(text);
  } catch (const py::error_already_set& e) {
    throw InputError(what + ": cannot be written as JSON (" + std::string(e.what()) + ")");
  }
}

TriMesh mesh_from_arrays(const MatrixX3d& vertices, const MatrixX3i& faces, const py::object& labels,
                         const std::string& what) {
  TriMesh t;
  t.V = vertices;
  t.F = faces;
  if (!labels.is_none()) {
    t.labels = labels.cast<Eigen::VectorXi>();
    if (t.labels.size() != t.F.rows())
      throw InputError(what + ": " + std::to_string(t.labels.size()) + " labels for " + std::to_string(t.F.rows()) +
                       " faces, expected one per face");
  }
  for (Eigen::Index i = 0; i < t.F.size(); ++i)
    if (t.F.data()[i] < 0 || t.F.data()[i] >= t.V.rows())
      throw InputError(what + ": face " + std::to_string(i / 3) + " refers to vertex " +
                       std::to_string(t.F.data()[i]) + ", expected 0.." + std::to_string(t.V.rows() - 1));
  if (!t.V.allFinite()) throw InputError(what + ": a vertex has a NaN or infinite coordinate");
  return t;
}

}  // namespace vtrecon::python

PYBIND11_MODULE(_vtrecon, m) {
  namespace py = pybind11;
  using namespace vtrecon::python;
  m.doc() = "VTRecon native module: vocal-tract reconstruction from articulator meshes (see docs/python.md).";
  m.attr("__version__") = VTRECON_VERSION;
  static py::exception<vtrecon::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<vtrecon::RunError> run_error(m, "RunError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const vtrecon::InputError& e) {
      input_error(e.what());
    } catch (const vtrecon::RunError& e) {
      run_error(e.what());
    } catch (const vtrecon::Error& e) {
      run_error(e.what());
    }
  });
  bind_mesh(m);
  bind_scene(m);
  bind_reconstruct(m);
  bind_volume(m);
  bind_acoustics(m);
  bind_render(m);
  bind_phantom(m);
}
