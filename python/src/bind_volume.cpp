// vtrecon.tetrahedralize(mesh, **options): CGAL Mesh_3 on a certified labelled surface (C++ tetrahedralize), options
// named as report.json's volume_mesh.options keys; returns arrays and the quality measures of `vtrecon quality`.
#include "convert.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/tet_quality.hpp>
#include <vtrecon/mesh/tetrahedralize.hpp>
#include <vtrecon/mesh/write_tet_mesh.hpp>

namespace vtrecon::python {
namespace {

// Every key of to_json(VolumeMeshOptions) may be given; its type must match the default's.
VolumeMeshOptions volume_options(const nlohmann::json& kwargs) {
  const std::string where = "tetrahedralize() keyword arguments";
  nlohmann::json j = to_json(VolumeMeshOptions{});
  std::string known;
  for (auto it = j.begin(); it != j.end(); ++it) known += (known.empty() ? "" : ", ") + it.key();
  for (auto it = kwargs.begin(); it != kwargs.end(); ++it) {
    if (!j.contains(it.key())) throw InputError(where + ": unknown option '" + it.key() + "' (expected one of: " + known + ")");
    const nlohmann::json& d = j[it.key()];
    const bool ok = d.is_boolean() ? it->is_boolean() : d.is_string() ? it->is_string() : it->is_number();
    if (!ok) throw InputError(where + ": " + it.key() + ": expected a value like " + d.dump() + ", found " + it->dump());
    j[it.key()] = *it;
  }
  VolumeMeshOptions o;
  o.facet_angle_deg = j["facet_angle_deg"];
  o.facet_size_mm = j["facet_size_mm"];
  o.facet_distance_mm = j["facet_distance_mm"];
  o.edge_size_mm = j["edge_size_mm"];
  o.cell_radius_edge_ratio = j["cell_radius_edge_ratio"];
  o.cell_size_mm = j["cell_size_mm"];
  o.label_border_angle_deg = j["label_border_angle_deg"];
  o.feature_angle_deg = j["feature_angle_deg"];
  o.protect_all_label_borders = j["protect_all_label_borders"];
  const std::string domain = j["domain"];
  if (domain != "implicit" && domain != "polyhedral")
    throw InputError(where + ": domain: expected \"implicit\" or \"polyhedral\", found \"" + domain + "\"");
  o.domain = domain == "implicit" ? VolumeDomain::implicit : VolumeDomain::polyhedral;
  o.odt = j["odt"];
  o.odt_max_iterations = j["odt_max_iterations"];
  o.lloyd = j["lloyd"];
  o.lloyd_max_iterations = j["lloyd_max_iterations"];
  o.perturb = j["perturb"];
  o.exude = j["exude"];
  o.sliver_bound_deg = j["sliver_bound_deg"];
  o.perturb_bound_deg = j["perturb_bound_deg"];
  o.perturb_max_radius_edge = j["perturb_max_radius_edge"];
  o.seed = j["seed"];
  o.max_vertices = j["max_vertices"];
  o.max_feature_edges = j["max_feature_edges"];
  o.check_input = j["check_input"];
  return o;
}

}  // namespace

void bind_volume(py::module_& m) {
  py::class_<TetMesh>(m, "TetMesh", "A tetrahedral mesh in mm with labelled boundary triangles.")
      .def_property_readonly("nodes", [](const TetMesh& t) { return MatrixX3d(t.V); })
      .def_property_readonly("tets", [](const TetMesh& t) { return MatrixX4i(t.T); })
      .def_property_readonly("subdomains", [](const TetMesh& t) { return Eigen::VectorXi(t.subdomains); })
      .def_property_readonly("boundary_faces", [](const TetMesh& t) { return MatrixX3i(t.B); })
      .def_property_readonly("boundary_labels", [](const TetMesh& t) { return Eigen::VectorXi(t.boundary_labels); })
      .def("quality", [](const TetMesh& t) { return to_python(to_json(tet_quality(t))); },
           "The measures `vtrecon quality --json` prints.")
      .def("save", [](const TetMesh& t, const std::string& path) { write_tet_mesh(t, path); }, py::arg("path"),
           "Writes .msh (Gmsh 4.1), .vtu, .mesh (MEDIT) or .node (TetGen) by extension.",
           py::call_guard<py::gil_scoped_release>());

  m.def("_tetrahedralize",
        [](const TriMesh& surface, const py::dict& options) {
          const VolumeMeshOptions o = volume_options(to_json_value(options, "tetrahedralize() keyword arguments"));
          VolumeMeshResult r;
          {
            py::gil_scoped_release nogil;
            r = tetrahedralize(surface, o);
          }
          return py::make_tuple(r.mesh, to_python(to_json(r.diagnostics)));
        },
        py::arg("surface"), py::arg("options"));
}

}  // namespace vtrecon::python
