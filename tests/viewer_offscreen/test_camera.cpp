// Camera presets: anatomy reads right (lips to the image's left in the lateral view, larynx at the bottom), the
// frame follows the landmarks, and fitted presets keep the whole scene inside the image.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <vtrecon/error.hpp>
#include <vtrecon/viewer_offscreen/camera.hpp>
#include <vtrecon/viewer_offscreen/render_scene.hpp>

#include "render_test_shapes.hpp"
#include "test_paths.hpp"

using namespace vtrecon;

namespace {

// Pixel centroid of the pixels close to a colour.
Eigen::Vector2d centroid_of(const Image& img, Rgb8 c, int tol = 6) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Rgb8 p = img.at(x, y);
      if (std::abs(p.r - c.r) <= tol && std::abs(p.g - c.g) <= tol && std::abs(p.b - c.b) <= tol) {
        sum += Eigen::Vector2d(x, y);
        ++n;
      }
    }
  return n ? Eigen::Vector2d(sum / n) : Eigen::Vector2d(-1, -1);
}

// A toy head in the documented frame (+x posterior, +z superior): lips block anterior-superior, larynx block
// posterior-inferior, both unlit-looking flat colours so they can be found by colour.
Scene toy_head(const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Scene s;
  auto add = [&](Role role, Eigen::Vector3d lo, Eigen::Vector3d hi) {
    Articulator a;
    a.role = role;
    a.name = role_label(role);
    a.mesh = test::make_box(lo, hi);
    for (int i = 0; i < a.mesh.num_vertices(); ++i) a.mesh.V.row(i) = (R * a.mesh.V.row(i).transpose()).transpose();
    s.articulators.push_back(std::move(a));
  };
  add(Role::lips, {40, -10, 90}, {50, 10, 100});
  add(Role::larynx, {115, -8, 20}, {130, 8, 35});
  s.landmarks.lips = R * Eigen::Vector3d(45, 0, 97);
  s.landmarks.glottis = R * Eigen::Vector3d(121, 0, 28.5);
  return s;
}

struct Found {
  Eigen::Vector2d lips, larynx;
};

Found render_toy(const Scene& s, ViewPreset v, Image* out = nullptr) {
  RenderOptions o;
  o.width = 200;
  o.height = 160;
  o.supersample = 1;
  const Camera c = fit_camera(v, scene_bounds(s, nullptr), anatomical_frame(s.landmarks), 200.0 / 160.0);
  const RenderResult r = render_meshes(scene_render_input(s, nullptr, {}, {}), c, o);
  if (out) *out = r.image;
  // The faces seen straight on in these views are lit by c * (ambient + diffuse * l_z); search loosely around it.
  const double k = lighting::ambient + lighting::diffuse * lighting::light_dir_camera[2];
  auto lit = [&](Rgb c) { return Rgb{c.r * k, c.g * k, c.b * k}.to8(); };
  return {centroid_of(r.image, lit(role_color(Role::lips)), 40), centroid_of(r.image, lit(role_color(Role::larynx)), 40)};
}

}  // namespace

TEST(Camera, ParseViewNames) {
  EXPECT_EQ(parse_view("lateral"), ViewPreset::lateral);
  EXPECT_EQ(parse_view("oblique"), ViewPreset::oblique);
  EXPECT_EQ(view_name(ViewPreset::superior), "superior");
  try {
    parse_view("sideways");
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("sideways"), std::string::npos);
    EXPECT_NE(m.find("lateral, frontal, superior, posterior, oblique"), std::string::npos);
  }
}

TEST(Camera, FrameFromLandmarks) {
  const Landmarks none;
  const AnatomicalFrame d = anatomical_frame(none);
  EXPECT_FALSE(d.from_landmarks);
  EXPECT_TRUE(d.anterior.isApprox(-Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(d.anterior.cross(d.left).dot(d.superior), 1.0, 1e-12);  // right-handed

  // The phantom's convention: glottis at the origin, pharynx up +z, mouth towards +y.
  Landmarks ph;
  ph.glottis = {0, 0, 0};
  ph.lips = {0, 80, 95};
  const AnatomicalFrame f = anatomical_frame(ph);
  EXPECT_TRUE(f.from_landmarks);
  EXPECT_NEAR(f.anterior.dot(Eigen::Vector3d::UnitY()), 1.0, 1e-12);
  EXPECT_NEAR(f.superior.z(), 1.0, 1e-12);
  EXPECT_NEAR(f.anterior.cross(f.left).dot(f.superior), 1.0, 1e-12);

  // A midline in the tilted plane x = z: the lateral axis is that plane's normal.
  Landmarks tilted;
  tilted.glottis = {0, 0, 0};
  tilted.lips = {50, -80, 50};
  tilted.midline = {{0, 0, 0}, {40, 0, 40}, {60, -40, 60}, {50, -80, 50}};
  const AnatomicalFrame t = anatomical_frame(tilted);
  EXPECT_TRUE(t.from_landmarks);
  EXPECT_NEAR(std::abs(t.left.dot(Eigen::Vector3d(1, 0, -1).normalized())), 1.0, 1e-9);
  EXPECT_GT(t.anterior.dot(tilted.lips - tilted.glottis), 0);
  EXPECT_NEAR(t.anterior.cross(t.left).dot(t.superior), 1.0, 1e-9);
}

TEST(Camera, LateralViewPutsLipsLeftAndLarynxLow) {
  const Found f = render_toy(toy_head(), ViewPreset::lateral);
  ASSERT_GE(f.lips.x(), 0);
  ASSERT_GE(f.larynx.x(), 0);
  EXPECT_LT(f.lips.x(), f.larynx.x());  // anterior to the left
  EXPECT_GT(f.larynx.y(), f.lips.y());  // inferior lower in the image (rows grow downwards)
}

TEST(Camera, PresetsFollowTheLandmarksOfARotatedScene) {
  // The same head turned 90 degrees about the vertical: anterior is now -y; the preset must still put lips left.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Found f = render_toy(toy_head(R), ViewPreset::lateral);
  ASSERT_GE(f.lips.x(), 0);
  ASSERT_GE(f.larynx.x(), 0);
  EXPECT_LT(f.lips.x(), f.larynx.x());
  EXPECT_GT(f.larynx.y(), f.lips.y());
  // Superior view: anterior is up in the image.
  const Found s = render_toy(toy_head(R), ViewPreset::superior);
  ASSERT_GE(s.lips.x(), 0);
  EXPECT_LT(s.lips.y(), s.larynx.y());
}

TEST(Camera, FittedPresetsKeepTheSceneInsideTheImage) {
  const Scene s = toy_head();
  for (ViewPreset v : {ViewPreset::lateral, ViewPreset::frontal, ViewPreset::superior, ViewPreset::posterior,
                       ViewPreset::oblique}) {
    for (bool ortho : {false, true}) {
      RenderOptions o;
      o.width = 160;
      o.height = 120;
      o.supersample = 1;
      const Camera c =
          fit_camera(v, scene_bounds(s, nullptr), anatomical_frame(s.landmarks), 160.0 / 120.0, ortho, 0.05);
      const RenderResult r = render_meshes(scene_render_input(s, nullptr, {}, {}), c, o);
      int x0 = o.width, x1 = -1, y0 = o.height, y1 = -1;
      for (int y = 0; y < o.height; ++y)
        for (int x = 0; x < o.width; ++x)
          if (!(r.image.at(x, y) == palette::background.to8())) {
            x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
          }
      SCOPED_TRACE(view_name(v) + (ortho ? " ortho" : " perspective"));
      ASSERT_GE(x1, 0) << "nothing drawn";
      EXPECT_GT(x0, 0);
      EXPECT_GT(y0, 0);
      EXPECT_LT(x1, o.width - 1);
      EXPECT_LT(y1, o.height - 1);
      // Fitted, not lost in the middle: the drawing spans at least half the width or height.
      EXPECT_TRUE(x1 - x0 > o.width / 2 || y1 - y0 > o.height / 2) << x0 << " " << x1 << " " << y0 << " " << y1;
    }
  }
}

TEST(Camera, ExplicitCameraIsChecked) {
  Camera c;
  c.up = (c.target - c.eye);  // parallel to the view
  EXPECT_THROW(check_camera(c, "test"), InputError);
  c.up = {0, 0, 1};
  c.fov_deg = 0;
  EXPECT_THROW(check_camera(c, "test"), InputError);
  c.fov_deg = 40;
  EXPECT_NO_THROW(check_camera(c, "test"));
  c.orthographic = true;
  EXPECT_THROW(check_camera(c, "test"), InputError);  // no ortho height
}
