// vtrecon.render(scene, surface=None, view=...): an off-screen picture (OSMesa) as an H x W x 3 uint8 array.
#include <pybind11/numpy.h>

#include <cstring>
#include <optional>

#include "convert.hpp"
#include <vtrecon/viewer_offscreen/image.hpp>
#include <vtrecon/viewer_offscreen/render_scene.hpp>

namespace vtrecon::python {

void bind_render(py::module_& m) {
  m.def("render",
        [](const Scene& scene, const std::optional<TriMesh>& surface, const std::string& view, int width, int height,
           bool articulators, double articulator_opacity, int supersample) {
          check_image_size(width, height, "render()");
          SceneStyle style;
          style.articulators = articulators;
          style.articulator_opacity = articulator_opacity;
          const TriMesh* cavity = surface && surface->num_faces() > 0 ? &*surface : nullptr;
          const ViewPreset preset = parse_view(view);
          RenderResult r;
          {
            py::gil_scoped_release nogil;
            const RenderInput input = scene_render_input(scene, cavity, {}, {}, style);
            const Camera camera = fit_camera(preset, scene_bounds(scene, cavity), anatomical_frame(scene.landmarks),
                                             static_cast<double>(width) / height);
            RenderOptions o;
            o.width = width;
            o.height = height;
            o.supersample = supersample;
            r = render_meshes(input, camera, o);
          }
          py::array_t<std::uint8_t> img({r.image.height, r.image.width, 3});
          std::memcpy(img.mutable_data(), r.image.rgb.data(), r.image.rgb.size());
          return img;
        },
        py::arg("scene"), py::arg("surface") = py::none(), py::arg("view") = "lateral", py::arg("width") = 800,
        py::arg("height") = 600, py::arg("articulators") = true, py::arg("articulator_opacity") = 1.0,
        py::arg("supersample") = 2,
        "Renders the scene's articulators and a cavity surface (labels coloured) from a preset view (lateral, "
        "frontal, superior, posterior, oblique); returns height x width x 3 uint8 RGB, top row first.");
}

}  // namespace vtrecon::python
