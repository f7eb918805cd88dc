#include <vtrecon/cavity/reconstruct_sequence.hpp>

#include <tbb/parallel_pipeline.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <optional>
#include <vtrecon/error.hpp>

namespace vtrecon {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// One frame travelling through the pipeline. The scene is owned here only when the source produced it.
struct Token {
  int index = 0;
  std::optional<Scene> owned;
  SequenceFrame frame;
  std::exception_ptr failure;  // anything but a RunError: stops the sequence
  std::string failure_text;
  bool input_error = false;
};

std::string frame_name(const SequenceOptions& seq, int i) {
  return "frame " + std::to_string(seq.frame_numbers.empty() ? i : seq.frame_numbers[static_cast<size_t>(i)]);
}

// `scene_of(k, storage)` returns frame k's scene, filling `storage` when it has to produce one.
using SceneOf = std::function<const Scene&(int, std::optional<Scene>&)>;

SequenceResult run(int frames, const SceneOf& scene_of, const ReconstructOptions& options,
                   const SequenceOptions& seq, const FrameSink& sink, const std::function<void(double)>& progress) {
  if (frames < 0) throw InputError("reconstruct_sequence: the frame count must be >= 0, got " + std::to_string(frames));
  if (seq.threads < 0)
    throw InputError("reconstruct_sequence: threads must be >= 1 (or 0 for every core), got " +
                     std::to_string(seq.threads));
  if (!std::isfinite(seq.frame_time_limit_s) || seq.frame_time_limit_s < 0)
    throw InputError("reconstruct_sequence: frame_time_limit_s must be a finite number of seconds >= 0 (0 = none), "
                     "got " + std::to_string(seq.frame_time_limit_s));
  if (!seq.frame_numbers.empty() && static_cast<int>(seq.frame_numbers.size()) != frames)
    throw InputError("reconstruct_sequence: frame_numbers names " + std::to_string(seq.frame_numbers.size()) +
                     " frames, expected " + std::to_string(frames) + " (or none)");
  const auto t0 = Clock::now();
  SequenceResult out;
  // More threads than cores would only add tokens in flight: TBB has no more workers to give.
  const int cores = tbb::info::default_concurrency();
  tbb::task_arena arena = seq.threads == 0 ? tbb::task_arena() : tbb::task_arena(std::min(seq.threads, cores));
  arena.initialize();
  out.threads = arena.max_concurrency();
  if (frames == 0) return out;
  if (!sink) out.frames.reserve(static_cast<size_t>(frames));

  std::atomic<bool> stop{false};
  int next = 0, done = 0;
  std::exception_ptr failure;
  std::string failure_text;
  bool failure_is_input = false;
  int failure_frame = -1;

  auto produce = [&](tbb::flow_control& fc) -> std::shared_ptr<Token> {
    if (next >= frames || stop.load()) {
      fc.stop();
      return nullptr;
    }
    auto t = std::make_shared<Token>();
    t->index = next++;
    return t;
  };
  auto reconstruct = [&](std::shared_ptr<Token> t) -> std::shared_ptr<Token> {
    if (stop.load()) return t;
    SequenceFrame& f = t->frame;
    f.index = t->index;
    try {
      // The frame's own copy of the options when it has its own deadline (the copy is small next to a frame).
      std::optional<ReconstructOptions> timed;
      if (seq.frame_time_limit_s > 0) {
        timed.emplace(options);
        timed->deadline = Deadline::after(seq.frame_time_limit_s, frame_name(seq, t->index));
      }
      const ReconstructOptions& fo = timed ? *timed : options;
      const Scene& scene = scene_of(t->index, t->owned);
      fo.deadline.check("loading the scene");
      const auto tb = Clock::now();
      const EmbreeScene bvh = build_scene_bvh(scene);
      f.bvh_seconds = since(tb);
      fo.deadline.check("building the ray-casting BVH");
      f.result = reconstruct_frame(scene, bvh, fo);
      f.result.times.bvh = f.bvh_seconds;
      if (!seq.keep_slices) std::vector<PlaneSlice>().swap(f.result.slices);
    } catch (const InputError& e) {
      t->failure = std::current_exception();
      t->failure_text = e.what();
      t->input_error = true;
    } catch (const RunError& e) {
      f.result = FrameResult{};
      f.error = e.what();
    } catch (...) {
      t->failure = std::current_exception();
    }
    t->owned.reset();  // the scene is not needed once the frame is done: keep the tokens in flight small
    return t;
  };
  // serial_in_order: frames arrive here in index order, so the first failure seen is the lowest failing frame.
  auto deliver = [&](std::shared_ptr<Token> t) {
    if (failure_frame >= 0) return;
    if (t->failure) {
      failure = t->failure;
      failure_text = t->failure_text;
      failure_is_input = t->input_error;
      failure_frame = t->index;
      stop.store(true);
      return;
    }
    if (!t->frame.error.empty()) out.failed_frames.push_back(t->index);
    if (sink) sink(std::move(t->frame));
    else out.frames.push_back(std::move(t->frame));
    ++done;
    if (progress) progress(double(done) / double(frames));
  };

  arena.execute([&] {
    tbb::parallel_pipeline(
        static_cast<size_t>(2 * out.threads),
        tbb::make_filter<void, std::shared_ptr<Token>>(tbb::filter_mode::serial_in_order, produce) &
            tbb::make_filter<std::shared_ptr<Token>, std::shared_ptr<Token>>(tbb::filter_mode::parallel,
                                                                              reconstruct) &
            tbb::make_filter<std::shared_ptr<Token>, void>(tbb::filter_mode::serial_in_order, deliver));
  });

  if (failure) {
    if (failure_is_input)
      throw InputError("reconstruct_sequence: frame " + std::to_string(failure_frame) + ": " + failure_text);
    std::rethrow_exception(failure);
  }
  out.seconds = since(t0);
  out.frames_per_second = out.seconds > 0 ? frames / out.seconds : 0.0;
  return out;
}

}  // namespace

SequenceResult reconstruct_sequence(int frames, const FrameSource& source, const ReconstructOptions& options,
                                    const SequenceOptions& sequence, const FrameSink& sink,
                                    const std::function<void(double)>& progress) {
  if (!source && frames > 0) throw InputError("reconstruct_sequence: no frame source given");
  return run(
      frames,
      [&](int k, std::optional<Scene>& storage) -> const Scene& {
        storage.emplace(source(k));
        return *storage;
      },
      options, sequence, sink, progress);
}

SequenceResult reconstruct_sequence(std::span<const Scene> scenes, const ReconstructOptions& options,
                                    const SequenceOptions& sequence, const FrameSink& sink,
                                    const std::function<void(double)>& progress) {
  return run(
      static_cast<int>(scenes.size()),
      [&](int k, std::optional<Scene>&) -> const Scene& { return scenes[static_cast<size_t>(k)]; }, options,
      sequence, sink, progress);
}

}  // namespace vtrecon
