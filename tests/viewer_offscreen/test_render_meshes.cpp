// Renderer tests: geometry measured in pixels against exact expectations, colours against the documented lighting.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include <vtrecon/error.hpp>
#include <vtrecon/viewer_offscreen/render_meshes.hpp>
#include <vtrecon/viewer_offscreen/render_scene.hpp>

#include "render_test_shapes.hpp"
#include "test_paths.hpp"

using namespace vtrecon;

namespace {

MeshDraw md(const TriMesh* m, Rgb c = palette::cavity, double opacity = 1.0) {
  MeshDraw d;
  d.mesh = m;
  d.color = c;
  d.opacity = opacity;
  return d;
}

double luminance(Rgb8 c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

// Fractional coverage of a single-colour object over a uniform background, summed over pixels: edge pixels count
// by how far their colour moved from the background towards the object's colour.
double coverage_px(const Image& img, Rgb8 bg, Rgb8 fg) {
  const double lb = luminance(bg), lf = luminance(fg);
  double sum = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) sum += std::clamp((lb - luminance(img.at(x, y))) / (lb - lf), 0.0, 1.0);
  return sum;
}

Camera front_ortho(double height_mm) {
  Camera c;
  c.eye = {0, -10, 0};
  c.target = {0, 0, 0};
  c.up = {0, 0, 1};
  c.orthographic = true;
  c.ortho_height = height_mm;
  return c;
}

// Colour of a face seen along its normal under the documented light: c * (ambient + diffuse * l_z).
Rgb8 lit_facing(Rgb c) {
  const double k = lighting::ambient + lighting::diffuse * lighting::light_dir_camera[2];
  return Rgb{c.r * k, c.g * k, c.b * k}.to8();
}

void expect_near_rgb(Rgb8 got, Rgb8 want, int tol) {
  EXPECT_NEAR(got.r, want.r, tol);
  EXPECT_NEAR(got.g, want.g, tol);
  EXPECT_NEAR(got.b, want.b, tol);
}

}  // namespace

TEST(RenderMeshes, UnitCubeFromTheFrontCoversExpectedFraction) {
  const TriMesh cube = test::make_box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5});
  RenderInput in;
  in.meshes.push_back(md(&cube, Rgb::from_hex(0x333333)));
  RenderOptions o;
  o.width = 301;  // odd size: the cube's edges fall inside pixels, so antialiasing is exercised
  o.height = 241;
  const Camera cam = front_ortho(2.0);  // 2 mm tall view: the cube covers half the height
  const RenderResult r = render_meshes(in, cam, o);
  EXPECT_EQ(r.supersample_used, 3);
  const double px_per_mm = o.height / 2.0;
  const double expected = (px_per_mm * 1.0) * (px_per_mm * 1.0) / (o.width * o.height);
  const double got = coverage_px(r.image, palette::background.to8(), lit_facing(Rgb::from_hex(0x333333))) /
                     (o.width * o.height);
  EXPECT_NEAR(got, expected, 0.01 * expected) << "expected fraction " << expected;
}

TEST(RenderMeshes, SphereSilhouetteHasExpectedRadius) {
  const TriMesh sphere = test::make_icosphere({0, 0, 0}, 10.0, 5);
  RenderInput in;
  in.meshes.push_back(md(&sphere, Rgb::from_hex(0x000000)));
  RenderOptions o;
  o.width = 400;
  o.height = 400;
  const Rgb8 bg = palette::background.to8(), fg{0, 0, 0};
  {  // orthographic: radius = r / (ortho_height / 2) * height / 2
    const RenderResult r = render_meshes(in, front_ortho(50.0), o);
    const double expected = 10.0 / 25.0 * 200.0;
    const double got = std::sqrt(coverage_px(r.image, bg, fg) / M_PI);
    EXPECT_NEAR(got, expected, 1.0);
    // And it is a circle: the half-width of the centre row matches the radius as well.
    int left = o.width, right = -1;
    for (int x = 0; x < o.width; ++x)
      if (luminance(r.image.at(x, o.height / 2)) < 128) left = std::min(left, x), right = std::max(right, x);
    EXPECT_NEAR(0.5 * (right - left + 1), expected, 1.0);
  }
  {  // perspective from 60 mm: the silhouette is the cone tangent to the sphere
    Camera c;
    c.eye = {0, -60, 0};
    c.up = {0, 0, 1};
    c.fov_deg = 30;
    const RenderResult r = render_meshes(in, c, o);
    const double expected = std::tan(std::asin(10.0 / 60.0)) / std::tan(15.0 * M_PI / 180.0) * 200.0;
    const double got = std::sqrt(coverage_px(r.image, bg, fg) / M_PI);
    EXPECT_NEAR(got, expected, 1.0);
  }
}

TEST(RenderMeshes, CentreColourIsTheRoleColourUnderDocumentedLighting) {
  const TriMesh cube = test::make_box({-5, -5, -5}, {5, 5, 5});
  for (Role role : {Role::tongue, Role::velum, Role::pharynx, Role::mandible}) {
    RenderInput in;
    in.meshes.push_back(md(&cube, role_color(role)));
    RenderOptions o;
    o.width = 64;
    o.height = 48;
    const RenderResult r = render_meshes(in, front_ortho(20), o);
    expect_near_rgb(r.image.at(32, 24), lit_facing(role_color(role)), 2);
  }
  // Roles are told apart: every pair of palette colours differs clearly.
  for (int a = 0; a <= static_cast<int>(Role::other); ++a)
    for (int b = a + 1; b <= static_cast<int>(Role::other); ++b) {
      const Rgb ca = role_color(static_cast<Role>(a)), cb = role_color(static_cast<Role>(b));
      const double d = std::abs(ca.r - cb.r) + std::abs(ca.g - cb.g) + std::abs(ca.b - cb.b);
      EXPECT_GT(d, 0.1) << role_label(static_cast<Role>(a)) << " vs " << role_label(static_cast<Role>(b));
    }
}

TEST(RenderMeshes, EmptySceneIsBackgroundOnly) {
  RenderOptions o;
  o.width = 50;
  o.height = 30;
  o.background = Rgb::from_hex(0x204060);
  const RenderResult r = render_meshes({}, front_ortho(10), o);
  ASSERT_EQ(r.image.rgb.size(), 50u * 30u * 3u);
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) ASSERT_EQ(r.image.at(x, y), (Rgb8{0x20, 0x40, 0x60}));
  EXPECT_EQ(r.triangles, 0);
}

TEST(RenderMeshes, TransparentMeshBlendsWithWhatIsBehind) {
  const TriMesh back = test::make_box({-5, 5, -5}, {5, 6, 5});
  const TriMesh front = test::make_box({-3, -1, -3}, {3, 0, 3});
  const Rgb red = Rgb::from_hex(0xCC0000), blue = Rgb::from_hex(0x0000CC);
  RenderInput in;
  in.meshes.push_back(md(&back, red));
  in.meshes.push_back(md(&front, blue, 0.5));
  RenderOptions o;
  o.width = 80;
  o.height = 80;
  const RenderResult r = render_meshes(in, front_ortho(20), o);
  const Rgb8 a = lit_facing(red), b = lit_facing(blue);
  // A closed glass box is two layers (its back and front faces, both facing the camera, both 50 %):
  // red * 0.25 + blue * 0.75.
  auto mix = [](int x, int y) { return static_cast<std::uint8_t>(std::lround(0.25 * x + 0.75 * y)); };
  expect_near_rgb(r.image.at(40, 40), Rgb8{mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)}, 3);
  // Outside the glass the red box is seen unblended.
  expect_near_rgb(r.image.at(40, 22), a, 2);  // z = 4.4 mm: behind no glass
}

TEST(RenderMeshes, LinesAndPlanesAreDrawn) {
  RenderInput in;
  LineDraw l;
  l.points = {{-4, 0, 0}, {4, 0, 0}};
  l.color = Rgb::from_hex(0x000000);
  l.width_px = 3;
  in.lines.push_back(l);
  PlaneDraw p;
  p.plane.origin = {0, 0, 2};
  p.plane.normal = {0, 1, 0};
  p.plane.u = {1, 0, 0};
  p.plane.v = {0, 0, -1};  // (u, v, normal) right-handed
  p.half_u = 2;
  p.half_v = 1;
  p.opacity = 1.0;
  p.outline = false;
  p.color = Rgb::from_hex(0x009E73);
  in.planes.push_back(p);
  RenderOptions o;
  o.width = 100;
  o.height = 100;
  const RenderResult r = render_meshes(in, front_ortho(10), o);
  EXPECT_EQ(r.image.at(50, 50), (Rgb8{0, 0, 0}));   // the line through the centre
  EXPECT_EQ(r.image.at(50, 45), (Rgb8{255, 255, 255}));  // beside it
  const double pf = lighting::ambient + lighting::diffuse * lighting::light_dir_camera[2];
  // The plane rectangle: centre at z = 2 mm -> 20 px above the centre; facing the camera (two-sided lighting).
  expect_near_rgb(r.image.at(50, 30), Rgb{0, 0x9E / 255.0 * pf, 0x73 / 255.0 * pf}.to8(), 2);
  EXPECT_EQ(r.image.at(80, 30), (Rgb8{255, 255, 255}));  // outside its 4 mm width
}

TEST(RenderMeshes, RepeatRendersAreByteIdentical) {
  const TriMesh sphere = test::make_icosphere({0, 0, 0}, 10.0, 3);
  const TriMesh box = test::make_box({-15, 2, -8}, {15, 12, -2});
  RenderInput in;
  in.meshes.push_back(md(&sphere, role_color(Role::tongue)));
  in.meshes.push_back(md(&box, role_color(Role::mandible), 0.4));
  LineDraw l;
  l.points = {{-12, -12, 0}, {0, -12, 12}, {12, -12, 0}};
  in.lines.push_back(l);
  PlaneDraw p;
  p.plane.u = {1, 0, 0};
  p.plane.v = {0, 1, 0};
  p.plane.normal = {0, 0, 1};
  in.planes.push_back(p);
  Camera c;
  c.eye = {30, -60, 25};
  c.up = {0, 0, 1};
  RenderOptions o;
  o.width = 320;
  o.height = 200;
  OffscreenRenderer renderer;
  const RenderResult a = renderer.render(in, c, o);
  const RenderResult b = renderer.render(in, c, o);
  const RenderResult fresh = render_meshes(in, c, o);
  EXPECT_TRUE(a.image.rgb == b.image.rgb);
  EXPECT_TRUE(a.image.rgb == fresh.image.rgb);
  const auto dir = test::scratch_dir("repeat");
  write_png(a.image, dir / "a.png");
  write_png(fresh.image, dir / "b.png");
  auto bytes = [](const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(f), {});
  };
  EXPECT_EQ(bytes(dir / "a.png"), bytes(dir / "b.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "a.png.tmp"));
  const Image back = read_png(dir / "a.png");
  EXPECT_TRUE(back.rgb == a.image.rgb);
}

TEST(RenderMeshes, BadInputGivesClearErrors) {
  RenderOptions o;
  o.width = 0;
  try {
    render_meshes({}, front_ortho(1), o);
    FAIL() << "zero width accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
  o.width = 100;
  o.height = 100000;
  EXPECT_THROW(render_meshes({}, front_ortho(1), o), InputError);
  o.height = 100;
  Camera bad = front_ortho(1);
  bad.target = bad.eye;
  EXPECT_THROW(render_meshes({}, bad, o), InputError);
  RenderInput in;
  in.meshes.push_back(md(nullptr));
  EXPECT_THROW(render_meshes(in, front_ortho(1), o), InputError);
  TriMesh broken = test::make_box({0, 0, 0}, {1, 1, 1});
  broken.F(0, 0) = 99;
  in.meshes[0].mesh = &broken;
  EXPECT_THROW(render_meshes(in, front_ortho(1), o), InputError);

  const Image img(4, 4);
  const auto dir = test::scratch_dir("bad_png");
  EXPECT_THROW(write_png(img, "/nonexistent_dir_vtrecon/x.png"), InputError);
  { std::ofstream(dir / "file") << "x"; }
  EXPECT_THROW(write_png(img, dir / "file" / "x.png"), InputError);  // parent is a file
  EXPECT_THROW(write_png(img, dir), InputError);                      // a folder, not a file
  EXPECT_THROW(read_png(dir / "file"), InputError);
}

TEST(RenderMeshes, LargeSizeReducesSupersamplingInsteadOfFailing) {
  RenderOptions o;
  o.width = 6000;
  o.height = 10;
  o.supersample = 4;
  const RenderResult r = render_meshes({}, front_ortho(1), o);
  EXPECT_EQ(r.supersample_used, 2);  // 6000 * 3 > 16384
  EXPECT_EQ(r.image.width, 6000);
}
