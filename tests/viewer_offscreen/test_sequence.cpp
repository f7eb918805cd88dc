// Sequences: a 30-frame phantom sequence renders to 30 sorted PNGs with one camera, a time stamp, an optional mp4.
#include <gtest/gtest.h>

#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/viewer_offscreen/render_sequence.hpp>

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
  EXPECT_GT(r.seconds_per_frame, 0);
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
