// vtrecon.Mesh (a labelled triangle mesh as numpy arrays), load_mesh / Mesh.save, check_mesh.
#include "convert.hpp"
#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/labels.hpp>

namespace vtrecon::python {

void bind_mesh(py::module_& m) {
  py::class_<TriMesh>(m, "Mesh", "A triangle mesh in mm: vertices (N x 3 float64), faces (M x 3 int32, counter-"
                                 "clockwise seen from outside), labels (M int32, or empty).")
      .def(py::init([](const MatrixX3d& v, const MatrixX3i& f, const py::object& labels) {
             return mesh_from_arrays(v, f, labels, "Mesh()");
           }),
           py::arg("vertices"), py::arg("faces"), py::arg("labels") = py::none())
      .def_property_readonly("vertices", [](const TriMesh& t) { return MatrixX3d(t.V); })
      .def_property_readonly("faces", [](const TriMesh& t) { return MatrixX3i(t.F); })
      .def_property_readonly("labels", [](const TriMesh& t) { return Eigen::VectorXi(t.labels); })
      .def_readwrite("name", &TriMesh::name)
      .def_property_readonly("label_names", [](const TriMesh& t) {
        py::dict d;
        for (Eigen::Index i = 0; i < t.labels.size(); ++i) d[py::int_(t.labels(i))] = surface_label_name(t.labels(i));
        return d;
      }, "{label: name} for the labels present (inlet, outlet, bridge, cap, wall_<k>)")
      .def("save", [](const TriMesh& t, const std::string& path) { save_mesh(t, path); }, py::arg("path"),
           "Writes .ply, .stl, .obj or .vtp (chosen by extension; see docs/outputs.md), atomically.",
           py::call_guard<py::gil_scoped_release>())
      .def("__repr__", [](const TriMesh& t) {
        return "<vtrecon.Mesh " + t.name + ": " + std::to_string(t.num_vertices()) + " vertices, " +
               std::to_string(t.num_faces()) + " faces" + (t.has_labels() ? ", labelled>" : ">");
      })
      .def(py::pickle([](const TriMesh& t) { return py::make_tuple(MatrixX3d(t.V), MatrixX3i(t.F),
                                                                   Eigen::VectorXi(t.labels), t.name); },
                      [](const py::tuple& s) {
                        TriMesh t;
                        t.V = s[0].cast<MatrixX3d>();
                        t.F = s[1].cast<MatrixX3i>();
                        t.labels = s[2].cast<Eigen::VectorXi>();
                        t.name = s[3].cast<std::string>();
                        return t;
                      }));

  m.def("load_mesh", [](const std::string& path) { return load_mesh(path); }, py::arg("path"),
        "Reads a mesh (PLY with labels, OBJ, STL, anything assimp reads), welded, in mm.",
        py::call_guard<py::gil_scoped_release>());

  m.def("check_mesh",
        [](const TriMesh& mesh, bool self_intersections) {
          CheckOptions o;
          o.self_intersections = self_intersections;
          MeshCheck c;
          {
            py::gil_scoped_release nogil;
            c = check_mesh(mesh, o);
          }
          py::dict d = to_python(to_json(c));
          d["certified"] = c.certified();
          d["problems"] = c.problems();
          return d;
        },
        py::arg("mesh"), py::arg("self_intersections") = true,
        "Topology, orientation, self-intersections and triangle quality, as `vtrecon check --json` reports them, "
        "plus 'certified' and 'problems'.");
}

}  // namespace vtrecon::python
