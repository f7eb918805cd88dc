// Sequences: a 30-frame phantom sequence renders to 30 sorted PNGs with one camera, a time stamp, an optional mp4;
// the standard picture set of a reconstruction.
#include <gtest/gtest.h>

#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/viewer_offscreen/render_sequence.hpp>
#include <vtrecon/viewer_offscreen/write_standard_pictures.hpp>

#include "render_test_shapes.hpp"
#include "test_paths.hpp"

using namespace vtrecon;

TEST(RenderSequence, PhantomSequenceGivesThirtyFrames) {
  std::vector<Scene> frames;
  std::vector<double> times;
  PhantomOptions po;
  po.resolution = 0.5;
  make_phantom_sequence(po, area_function_preset("a"), area_function_preset("i"), 30,
                        [&](int k, const PhantomResult& r) {
                          frames.push_back(r.scene);
                          times.push_back(0.01 * k);
                        });
  ASSERT_EQ(frames.size(), 30u);
  SequenceOptions o;
  o.out_dir = test::scratch_dir("sequence") / "frames";
  o.render.width = 240;
  o.render.height = 180;
  o.render.supersample = 2;
  o.style.articulator_opacity = 0.5;
  o.mp4 = true;
  o.fps = 10;
  const SequenceResult r = render_sequence(frames, times, o);
  ASSERT_EQ(r.frames.size(), 30u);
  EXPECT_EQ(r.frames.front().filename(), "frame_0000.png");
  EXPECT_EQ(r.frames.back().filename(), "frame_0029.png");
  EXPECT_TRUE(std::is_sorted(r.frames.begin(), r.frames.end()));
  const Image first = read_png(r.frames.front()), last = read_png(r.frames.back());
  EXPECT_EQ(first.width, 240);
  EXPECT_FALSE(first.rgb == last.rgb);  // the tract moved
  // The time stamp: dark text pixels in the top-left corner box.
  int dark = 0;
  for (int y = 0; y < 25; ++y)
    for (int x = 0; x < 100; ++x) dark += first.at(x, y).r < 80;
  EXPECT_GT(dark, 10);
  EXPECT_EQ(last.width, first.width);  // every frame has the same size (a video needs it)
  EXPECT_EQ(last.height, first.height);
  if (ffmpeg_available()) {
    ASSERT_TRUE(r.mp4.has_value()) << r.mp4_message;
    EXPECT_GT(std::filesystem::file_size(*r.mp4), 1000u);
  } else {
    EXPECT_FALSE(r.mp4_message.empty());
  }
}

TEST(RenderSequence, FixedCameraAndBadInput) {
  // Two frames, the second twice as large: with one camera the first fills less of the picture.
  std::vector<Scene> frames(2);
  for (int k = 0; k < 2; ++k) {
    Articulator a;
    a.role = Role::tongue;
    a.mesh = test::make_box({-5.0 * (k + 1), -5, -5}, {5.0 * (k + 1), 5, 5});
    frames[k].articulators.push_back(a);
  }
  SequenceOptions o;
  o.out_dir = test::scratch_dir("sequence_fixed");
  o.render.width = 100;
  o.render.height = 100;
  o.view = ViewPreset::lateral;  // the boxes grow along x, across the lateral view
  o.time_stamp = false;
  const SequenceResult r = render_sequence(frames, {}, o);
  ASSERT_EQ(r.frames.size(), 2u);
  auto drawn = [](const Image& img) {
    int n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) n += !(img.at(x, y) == palette::background.to8());
    return n;
  };
  const int a = drawn(read_png(r.frames[0])), b = drawn(read_png(r.frames[1]));
  EXPECT_NEAR(static_cast<double>(b) / a, 2.0, 0.15);

  EXPECT_THROW(render_sequence({}, {}, o), InputError);
  const double one_time[1] = {0.0};
  EXPECT_THROW(render_sequence(frames, one_time, o), InputError);
  SequenceOptions no_dir = o;
  no_dir.out_dir.clear();
  EXPECT_THROW(render_sequence(frames, {}, no_dir), InputError);
}

TEST(StandardPictures, PhantomWithCavityAndSections) {
  const PhantomResult ph = make_phantom({});
  // Sections from the phantom's exact stations (superellipse walls), every 20 mm.
  std::vector<Section> sections;
  for (std::size_t i = 0; i < ph.stations.size(); i += 20) {
    const PhantomStation& st = ph.stations[i];
    Section s;
    s.index = static_cast<int>(sections.size());
    s.s = st.s_mm;
    s.plane.origin = st.origin;
    s.plane.normal = st.normal;
    s.plane.u = st.u;
    s.plane.v = st.v;
    SectionPolygon p;
    for (int k = 0; k < 64; ++k) {
      const double t = 2 * M_PI * k / 64, c = std::cos(t), sn = std::sin(t);
      const double e = 2.0 / st.exponent;
      p.shape.outer.push_back({st.semi_u_mm * std::copysign(std::pow(std::abs(c), e), c),
                               st.semi_v_mm * std::copysign(std::pow(std::abs(sn), e), sn)});
    }
    s.polygons.push_back(p);
    update_measures(s);
    sections.push_back(s);
  }
  std::vector<SectionPlot> plots(sections.size());
  for (std::size_t i = 0; i < sections.size(); ++i) plots[i].section = &sections[i];
  AreaCurve truth;
  truth.label = "ground truth";
  for (const PhantomStation& st : ph.stations) {
    truth.s_mm.push_back(st.s_mm);
    truth.area_mm2.push_back(st.area_mm2);
  }
  StandardPicturesOptions o;
  o.render.width = 320;
  o.render.height = 240;
  o.render.supersample = 2;
  o.reference = &truth;
  o.tile_width = o.tile_height = 120;
  const auto dir = test::scratch_dir("standard_pictures");
  const auto files = write_standard_pictures(ph.scene, &ph.cavity, plots, dir, o);
  ASSERT_EQ(files.size(), 6u);
  for (const char* n : {"lateral.png", "frontal.png", "cavity_lateral.png", "cavity_oblique.png", "sections.png",
                        "area_function.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / n)) << n;
  // The cavity alone: blue-dominated pixels, nothing in the role colours.
  const Image cav = read_png(dir / "cavity_lateral.png");
  int blue = 0;
  for (int y = 0; y < cav.height; ++y)
    for (int x = 0; x < cav.width; ++x) {
      const Rgb8 p = cav.at(x, y);
      blue += p.b > p.r + 40 && p.b > p.g;
    }
  EXPECT_GT(blue, 500);
  // Polygon areas match the stations' exact areas to a few percent (64-gon of a superellipse).
  EXPECT_NEAR(sections[2].area / ph.stations[40].area_mm2, 1.0, 0.05);
}
