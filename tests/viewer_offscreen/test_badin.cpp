// The real ArtiSynth Badin articulators (../shared/meshes) rendered lateral: anatomy must read right.
#include <gtest/gtest.h>

#include <vtrecon/mesh/io.hpp>
#include <vtrecon/viewer_offscreen/render_scene.hpp>

#include "test_paths.hpp"

using namespace vtrecon;

namespace {

Scene badin_scene() {
  Scene s;
  const std::pair<const char*, Role> parts[] = {{"tongue", Role::tongue},   {"mandible", Role::mandible},
                                                {"maxilla", Role::maxilla}, {"velum", Role::velum},
                                                {"pharynx", Role::pharynx}, {"larynx", Role::larynx},
                                                {"hyoid", Role::hyoid},     {"lips", Role::face}};  // lips.obj: the face
  for (const auto& [name, role] : parts) {
    Articulator a;
    a.name = name;
    a.role = role;
    a.file = test::shared_dir() / "meshes/artisynth-badin" / (std::string(name) + ".obj");
    a.mesh = load_mesh(a.file);
    s.articulators.push_back(std::move(a));
  }
  s.landmarks.lips = {45, 0, 97};
  s.landmarks.glottis = {121, 0, 28.5};
  return s;
}

// Pixel centroid of the pixels an articulator alone covers (rendered by itself with the scene's camera).
Eigen::Vector2d centroid_alone(const Scene& s, int k, const Camera& c, const RenderOptions& o) {
  RenderInput in;
  MeshDraw d;
  d.mesh = &s.articulators[k].mesh;
  in.meshes.push_back(d);
  const Image img = render_meshes(in, c, o).image;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (!(img.at(x, y) == palette::background.to8())) sum += Eigen::Vector2d(x, y), ++n;
  return sum / std::max(n, 1);
}

}  // namespace

TEST(Badin, LateralViewReadsRight) {
  VTRECON_REQUIRE_SHARED();
  const Scene s = badin_scene();
  RenderOptions o;
  o.width = 800;
  o.height = 700;
  SceneStyle style;
  RenderInput in = scene_render_input(s, nullptr, {}, {}, style);
  in.meshes.back().opacity = 0.25;  // the face (lips.obj) would hide the tract
  in.meshes[1].opacity = 0.5;      // the mandible hides the tongue's side
  const Camera c = fit_camera(ViewPreset::lateral, scene_bounds(s, nullptr), anatomical_frame(s.landmarks), 800.0 / 700);
  const RenderResult r = render_meshes(in, c, o);
  write_png(r.image, test::scratch_dir("badin") / "badin_lateral.png");
  // Lips to the front (image left) of the pharynx wall, larynx below the velum.
  RenderOptions small = o;
  small.supersample = 1;
  const Eigen::Vector2d lips = centroid_alone(s, 7, c, small), pharynx = centroid_alone(s, 4, c, small);
  const Eigen::Vector2d larynx = centroid_alone(s, 5, c, small), velum = centroid_alone(s, 3, c, small);
  EXPECT_LT(lips.x(), pharynx.x());
  EXPECT_GT(larynx.y(), velum.y());
  EXPECT_GT(r.triangles, 10000);
}
