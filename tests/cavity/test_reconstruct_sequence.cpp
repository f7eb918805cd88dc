// reconstruct_sequence: frames in order, bit-identical to single-threaded reconstruct_frame calls whatever the
// thread count, failures of one frame recorded without stopping the others, bad input rethrown naming the frame.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <limits>
#include <vector>

#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/cavity/reconstruct_sequence.hpp>
#include <vtrecon/deadline.hpp>
#include <vtrecon/error.hpp>

using namespace vtrecon;

namespace {

// A short /a/ -> /i/ phantom sequence (no side branches: fixed connectivity, and quick to generate).
const std::vector<Scene>& sequence_scenes() {
  static const std::vector<Scene> scenes = [] {
    std::vector<Scene> s;
    PhantomOptions o;
    o.gap_mm = 0.5;
    o.overlap_mm = 1.0;
    o.resolution = 0.6;
    make_phantom_sequence(o, area_function_preset("a"), area_function_preset("i"), 5,
                          [&](int, const PhantomResult& r) { s.push_back(r.scene); });
    return s;
  }();
  return scenes;
}

ReconstructOptions los_tube() {
  ReconstructOptions o;
  o.method = BoundaryMethod::los;
  o.loft = LoftMethod::tube;
  o.planes = 40;
  o.los.rays = 512;
  o.tube.samples = 48;
  return o;
}

ReconstructOptions gc_tube() {
  ReconstructOptions o;
  o.method = BoundaryMethod::gc;
  o.loft = LoftMethod::tube;
  o.planes = 25;
  o.tube.samples = 48;
  return o;
}

void expect_same_sections(const std::vector<Section>& a, const std::vector<Section>& b, int frame) {
  ASSERT_EQ(a.size(), b.size()) << "frame " << frame;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].area, b[i].area) << "frame " << frame << " plane " << i;
    EXPECT_EQ(a[i].seed, b[i].seed) << "frame " << frame << " plane " << i;
    ASSERT_EQ(a[i].polygons.size(), b[i].polygons.size()) << "frame " << frame << " plane " << i;
    for (size_t k = 0; k < a[i].polygons.size(); ++k) {
      EXPECT_TRUE(a[i].polygons[k].shape.outer == b[i].polygons[k].shape.outer)
          << "frame " << frame << " plane " << i << " polygon " << k;
      EXPECT_TRUE(a[i].polygons[k].shape.outer_labels == b[i].polygons[k].shape.outer_labels)
          << "frame " << frame << " plane " << i << " polygon " << k;
    }
  }
}

void expect_same_frame(const FrameResult& a, const FrameResult& b, int frame) {
  expect_same_sections(a.sections, b.sections, frame);
  EXPECT_EQ(a.leaked_planes, b.leaked_planes) << "frame " << frame;
  EXPECT_EQ(a.loft_error, b.loft_error) << "frame " << frame;
  EXPECT_TRUE(a.surface.V == b.surface.V) << "frame " << frame << ": surface vertices differ";
  EXPECT_TRUE(a.surface.F == b.surface.F) << "frame " << frame << ": surface faces differ";
  EXPECT_TRUE(a.surface.labels == b.surface.labels) << "frame " << frame << ": surface labels differ";
  ASSERT_EQ(a.certification.has_value(), b.certification.has_value()) << "frame " << frame;
  if (a.certification) {
    EXPECT_EQ(a.certification->certified(), b.certification->certified()) << "frame " << frame;
  }
}

double section_area_sum(const FrameResult& r) {
  double sum = 0;
  for (const Section& s : r.sections) sum += s.area;
  return sum;
}

void check_threads_agree(const ReconstructOptions& ro) {
  const std::vector<Scene>& scenes = sequence_scenes();
  // The reference: plain single-threaded reconstruct_frame calls, no TBB arena involved.
  std::vector<FrameResult> direct;
  for (const Scene& s : scenes) {
    const EmbreeScene bvh = build_scene_bvh(s);
    direct.push_back(reconstruct_frame(s, bvh, ro));
  }
  for (int threads : {1, 2}) {
    SequenceOptions so;
    so.threads = threads;
    const SequenceResult r = reconstruct_sequence(scenes, ro, so);
    EXPECT_GE(r.threads, 1);
    EXPECT_LE(r.threads, threads);  // capped at the cores (a 1-core CI machine runs both cases on one thread)
    ASSERT_EQ(r.frames.size(), scenes.size()) << threads << " threads";
    EXPECT_TRUE(r.failed_frames.empty());
    // The frames are the sequence's own, not one frame repeated: /a/ and /i/ differ in their sections.
    EXPECT_NE(section_area_sum(r.frames.front().result), section_area_sum(r.frames.back().result));
    for (size_t k = 0; k < scenes.size(); ++k) {
      EXPECT_EQ(r.frames[k].index, static_cast<int>(k));
      EXPECT_TRUE(r.frames[k].error.empty()) << r.frames[k].error;
      EXPECT_TRUE(r.frames[k].result.slices.empty()) << "slices are dropped unless keep_slices";
      EXPECT_GT(section_area_sum(r.frames[k].result), 0.0) << "frame " << k << " reconstructed no section";
      expect_same_frame(direct[k], r.frames[k].result, static_cast<int>(k));
    }
  }
  // The phantom's tract changes from /a/ to /i/: the frames really differ (so "identical" above means something).
  EXPECT_NE(direct.front().sections[direct.front().sections.size() / 2].area,
            direct.back().sections[direct.back().sections.size() / 2].area);
  for (const FrameResult& f : direct) {
    ASSERT_TRUE(f.certification.has_value()) << f.loft_error;
    EXPECT_TRUE(f.certification->certified());
  }
}

}  // namespace

TEST(ReconstructSequence, LosTubeIsIdenticalOnOneAndTwoThreads) { check_threads_agree(los_tube()); }

TEST(ReconstructSequence, GcTubeIsIdenticalOnOneAndTwoThreads) { check_threads_agree(gc_tube()); }

TEST(ReconstructSequence, SinkReceivesTheFramesInOrderFromASource) {
  const std::vector<Scene>& scenes = sequence_scenes();
  std::atomic<int> produced{0};
  std::vector<int> order;
  std::vector<double> areas;
  SequenceOptions so;
  so.threads = 2;
  so.keep_slices = true;
  double last_progress = 0;
  const SequenceResult r = reconstruct_sequence(
      static_cast<int>(scenes.size()),
      [&](int k) {
        ++produced;
        return scenes[static_cast<size_t>(k)];
      },
      los_tube(), so,
      [&](SequenceFrame&& f) {
        order.push_back(f.index);
        EXPECT_FALSE(f.result.slices.empty()) << "keep_slices keeps the cuts";
        areas.push_back(f.result.sections[10].area);
      },
      [&](double p) {
        EXPECT_GE(p, last_progress);
        last_progress = p;
      });
  EXPECT_TRUE(r.frames.empty()) << "a sink takes the frames";
  EXPECT_EQ(produced.load(), static_cast<int>(scenes.size()));
  ASSERT_EQ(order.size(), scenes.size());
  for (size_t k = 0; k < order.size(); ++k) EXPECT_EQ(order[k], static_cast<int>(k));
  EXPECT_DOUBLE_EQ(last_progress, 1.0);
  EXPECT_GT(areas[0], 0.0);
}

TEST(ReconstructSequence, AFrameThatCannotBeReconstructedIsRecordedAndTheOthersGoOn) {
  const std::vector<Scene>& scenes = sequence_scenes();
  // Frame 1's articulators moved 500 mm away from its landmarks: every plane cuts nothing, the frame fails.
  std::vector<Scene> broken(scenes.begin(), scenes.begin() + 3);
  for (Articulator& a : broken[1].articulators) a.mesh.V.col(0).array() += 500.0;
  SequenceOptions so;
  so.threads = 2;
  const SequenceResult r = reconstruct_sequence(broken, los_tube(), so);
  ASSERT_EQ(r.frames.size(), 3u);
  EXPECT_EQ(r.failed_frames, std::vector<int>{1});
  EXPECT_NE(r.frames[1].error.find("no plane could be reconstructed"), std::string::npos) << r.frames[1].error;
  EXPECT_TRUE(r.frames[1].result.sections.empty());
  for (int k : {0, 2}) {
    EXPECT_TRUE(r.frames[k].error.empty()) << r.frames[k].error;
    ASSERT_TRUE(r.frames[k].result.certification.has_value());
    EXPECT_TRUE(r.frames[k].result.certification->certified());
  }
}

TEST(ReconstructSequence, BadInputStopsTheSequenceAndNamesTheFrame) {
  const std::vector<Scene>& scenes = sequence_scenes();
  SequenceOptions so;
  so.threads = 2;
  try {
    reconstruct_sequence(
        4,
        [&](int k) -> Scene {
          if (k == 2) throw InputError("frame file missing");
          return scenes[static_cast<size_t>(k)];
        },
        los_tube(), so);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 2: frame file missing"), std::string::npos) << e.what();
  }
  ReconstructOptions bad = los_tube();
  bad.spacing_mm = -1;
  EXPECT_THROW(reconstruct_sequence(scenes, bad, so), InputError);
  so.threads = -1;
  EXPECT_THROW(reconstruct_sequence(scenes, los_tube(), so), InputError);
  so.threads = 0;  // every core
  const SequenceResult none = reconstruct_sequence(std::span<const Scene>(), los_tube(), so);
  EXPECT_TRUE(none.frames.empty());
  EXPECT_GE(none.threads, 1);
}

// --frame-timeout's library side (SequenceOptions::frame_time_limit_s, ReconstructOptions::deadline): a limit that
// has passed stops each frame at its next check with a RunError naming the frame (by the caller's numbers), the
// limit and the stage; the other frames' fates are their own; a generous limit changes nothing.
TEST(ReconstructSequence, AFramePastItsTimeLimitFailsNamingTheFrameTheLimitAndTheStage) {
  const std::vector<Scene>& scenes = sequence_scenes();
  SequenceOptions so;
  so.threads = 2;
  so.frame_time_limit_s = 1e-9;  // passed by the first check, whatever the machine
  so.frame_numbers = {7, 8, 9};
  const SequenceResult r = reconstruct_sequence(
      3, [&](int k) { return scenes[static_cast<size_t>(k)]; }, los_tube(), so);
  ASSERT_EQ(r.frames.size(), 3u);
  EXPECT_EQ(r.failed_frames, (std::vector<int>{0, 1, 2}));
  for (int k = 0; k < 3; ++k) {
    const std::string& e = r.frames[static_cast<size_t>(k)].error;
    EXPECT_EQ(e.rfind("frame " + std::to_string(7 + k) + ": stopped at the time limit of 1e-09 s (wall clock, ", 0),
              0u) << e;
    EXPECT_NE(e.find(" s elapsed) in loading the scene"), std::string::npos) << e;
    EXPECT_TRUE(r.frames[static_cast<size_t>(k)].result.sections.empty());
  }
  // Inside reconstruct_frame: the first check is before the grid. A TimeLimitError is a RunError (exit code 1).
  ReconstructOptions ro = los_tube();
  ro.deadline = Deadline::after(1e-9, "frame 3");
  const EmbreeScene bvh = build_scene_bvh(scenes[0]);
  try {
    reconstruct_frame(scenes[0], bvh, ro);
    FAIL() << "expected TimeLimitError";
  } catch (const RunError& e) {
    EXPECT_NE(dynamic_cast<const TimeLimitError*>(&e), nullptr);
    EXPECT_NE(std::string(e.what()).find("frame 3: stopped at the time limit of 1e-09 s"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("in building the slicing grid"), std::string::npos) << e.what();
  }
}

TEST(ReconstructSequence, AGenerousTimeLimitChangesNothing) {
  const std::vector<Scene>& scenes = sequence_scenes();
  std::vector<FrameResult> direct;
  for (const Scene& s : scenes) direct.push_back(reconstruct_frame(s, build_scene_bvh(s), gc_tube()));
  SequenceOptions so;
  so.threads = 2;
  so.frame_time_limit_s = 1e6;
  const SequenceResult r = reconstruct_sequence(scenes, gc_tube(), so);
  ASSERT_EQ(r.frames.size(), scenes.size());
  EXPECT_TRUE(r.failed_frames.empty());
  for (size_t k = 0; k < scenes.size(); ++k) expect_same_frame(direct[k], r.frames[k].result, static_cast<int>(k));
}

TEST(ReconstructSequence, BadTimeLimitsAreInputErrors) {
  const std::vector<Scene>& scenes = sequence_scenes();
  for (double bad : {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    SequenceOptions so;
    so.frame_time_limit_s = bad;
    EXPECT_THROW(reconstruct_sequence(scenes, los_tube(), so), InputError) << bad;
    EXPECT_THROW(Deadline::after(bad, "frame 0"), InputError) << bad;
  }
  SequenceOptions so;
  so.frame_numbers = {1, 2};  // 5 frames
  EXPECT_THROW(reconstruct_sequence(scenes, los_tube(), so), InputError);
  // No limit: check never throws, whatever the start.
  Deadline none;
  none.start = Deadline::Clock::now() - std::chrono::hours(1);
  EXPECT_NO_THROW(none.check("anything"));
  EXPECT_FALSE(none.expired());
}
