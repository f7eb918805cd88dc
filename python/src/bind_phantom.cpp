// vtrecon.phantom(...): a phantom scene with a known cavity (make_phantom, docs/phantom.md), optionally written to
// a folder exactly as `vtrecon phantom --out DIR` does.
#include <filesystem>

#include "convert.hpp"
#include <vtrecon/biomech/area_function_mm.hpp>
#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/error.hpp>

namespace vtrecon::python {

void bind_phantom(py::module_& m) {
  m.def("phantom",
        [](const std::string& vowel, double gap_mm, double overlap_mm, double tissue_mm,
           const std::vector<std::string>& branches, double resolution, double noise_mm, unsigned seed,
           const std::string& out) {
          PhantomOptions o;
          o.area_function = area_function_preset(vowel);
          o.gap_mm = gap_mm;
          o.overlap_mm = overlap_mm;
          o.tissue_mm = tissue_mm;
          o.branches = branches;
          if (branches.size() == 1 && branches[0] == "all") o.branches = phantom_branch_names();
          o.resolution = resolution;
          o.noise_mm = noise_mm;
          o.seed = seed;
          PhantomResult r;
          {
            py::gil_scoped_release nogil;
            r = make_phantom(o);
            if (!out.empty()) write_phantom(r, o, out);
          }
          py::dict d;
          d["scene"] = r.scene;
          d["cavity"] = r.cavity;
          d["ground_truth"] = to_python(ground_truth_json(r, o));
          if (!out.empty()) d["scene_file"] = (std::filesystem::path(out) / "scene.json").string();
          return d;
        },
        py::arg("vowel") = "a", py::arg("gap_mm") = 0.0, py::arg("overlap_mm") = 0.0, py::arg("tissue_mm") = 10.0,
        py::arg("branches") = std::vector<std::string>{}, py::arg("resolution") = 1.0, py::arg("noise_mm") = 0.0,
        py::arg("seed") = 1u, py::arg("out") = "",
        "A phantom: {'scene': Scene, 'cavity': Mesh (ground truth), 'ground_truth': dict, 'scene_file' (with out)}. "
        "vowel: preset area function 'a', 'i' or 'u'; branches: names or ['all'].");
}

}  // namespace vtrecon::python
