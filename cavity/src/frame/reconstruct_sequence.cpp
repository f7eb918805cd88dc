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

// ThreadSanitizer builds (scripts/tsan.sh): Debian's TBB is not instrumented, so TSan cannot see the ordering TBB
// guarantees between the thread that starts a pipeline and its workers, from one filter to the next for a token, and
// between the successive runs of a serial filter; every datum handed over that way would be reported as a race. These
// annotations state exactly those guarantees (release where TBB hands over, acquire where it takes over) and nothing
// more, so races between our own accesses that TBB does not order are still reported. No-ops in other builds.
// The filter steps that carry the annotations are not instrumented themselves (NOT_TSAN_CHECKED): their only own
// accesses are to their captures, which TBB copies into its filter objects after any annotation could run; the
// filter bodies they call (produce, reconstruct, deliver and all below) are instrumented as usual (GCC does not
// inline an instrumented function into one that is not).
#if defined(__SANITIZE_THREAD__)
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
void happens_before(void* p) { __tsan_release(p); }
void happens_after(void* p) { __tsan_acquire(p); }
#define NOT_TSAN_CHECKED __attribute__((no_sanitize("thread")))
#else
void happens_before(void*) {}
void happens_after(void*) {}
#define NOT_TSAN_CHECKED
#endif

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

void validate_sequence_input(int frames, const SequenceOptions& seq) {
  if (frames < 0) throw InputError("reconstruct_sequence: the frame count must be >= 0, got " + std::to_string(frames));
  if (seq.threads < 0)
    throw InputError("reconstruct_sequence: threads must be >= 1 (or 0 for every core), got " +
                     std::to_string(seq.threads));
  if (!std::isfinite(seq.frame_time_limit_s) || seq.frame_time_limit_s < 0)
    throw InputError(
        "reconstruct_sequence: frame_time_limit_s must be a finite number of seconds >= 0 (0 = none), "
        "got " +
        std::to_string(seq.frame_time_limit_s));
  if (!seq.frame_numbers.empty() && static_cast<int>(seq.frame_numbers.size()) != frames)
    throw InputError("reconstruct_sequence: frame_numbers names " + std::to_string(seq.frame_numbers.size()) +
                     " frames, expected " + std::to_string(frames) + " (or none)");
}

// Reconstructs frame t.index into t.frame: a RunError is the frame's own failure (recorded, the sequence goes on),
// an InputError or anything else is kept in the token to stop the sequence.
void reconstruct_token(Token& t, const SceneOf& scene_of, const ReconstructOptions& options,
                       const SequenceOptions& seq) {
  SequenceFrame& f = t.frame;
  f.index = t.index;
  try {
    // The frame's own copy of the options when it has its own deadline (the copy is small next to a frame).
    std::optional<ReconstructOptions> timed;
    if (seq.frame_time_limit_s > 0) {
      timed.emplace(options);
      timed->deadline = Deadline::after(seq.frame_time_limit_s, frame_name(seq, t.index));
    }
    const ReconstructOptions& fo = timed ? *timed : options;
    const Scene& scene = scene_of(t.index, t.owned);
    fo.deadline.check("loading the scene");
    const auto tb = Clock::now();
    const EmbreeScene bvh = build_scene_bvh(scene);
    f.bvh_seconds = since(tb);
    fo.deadline.check("building the ray-casting BVH");
    f.result = reconstruct_frame(scene, bvh, fo);
    f.result.times.bvh = f.bvh_seconds;
    if (!seq.keep_slices) std::vector<PlaneSlice>().swap(f.result.slices);
  } catch (const InputError& e) {
    t.failure = std::current_exception();
    t.failure_text = e.what();
    t.input_error = true;
  } catch (const RunError& e) {
    f.result = FrameResult{};
    f.error = e.what();
  } catch (...) {
    t.failure = std::current_exception();
  }
  t.owned.reset();  // the scene is not needed once the frame is done: keep the tokens in flight small
}

// The three-stage TBB pipeline over the frames (produce a token, reconstruct it, deliver it in index order) and the
// state its serial stages share: the next frame to produce, the frames delivered, the first failure.
class SequencePipeline {
 public:
  SequencePipeline(int frames, const SceneOf& scene_of, const ReconstructOptions& options, const SequenceOptions& seq,
                   const FrameSink& sink, const std::function<void(double)>& progress, SequenceResult& out)
      : frames_(frames),
        scene_of_(scene_of),
        options_(options),
        seq_(seq),
        sink_(sink),
        progress_(progress),
        out_(out),
        tokens_(static_cast<size_t>(frames)) {}

  // Runs the pipeline in `arena` with 2 tokens in flight per thread.
  void run(tbb::task_arena& arena) {
    // The hand-offs TBB guarantees, stated for ThreadSanitizer (see happens_before above).
    auto produce_step = [this](tbb::flow_control& fc) NOT_TSAN_CHECKED {
      happens_after(&started_);
      happens_after(&produced_);
      Token* t = produce(fc);
      if (t) happens_before(t);
      happens_before(&produced_);
      return t;
    };
    auto reconstruct_step = [this](Token* t) NOT_TSAN_CHECKED {
      happens_after(&started_);
      happens_after(t);
      t = reconstruct(t);
      happens_before(t);
      return t;
    };
    auto deliver_step = [this](Token* t) NOT_TSAN_CHECKED {
      happens_after(&started_);
      happens_after(&delivered_);
      happens_after(t);
      deliver_and_free(t);
      happens_before(&delivered_);
    };
    happens_before(&started_);
    arena.execute([&] {
      tbb::parallel_pipeline(static_cast<size_t>(2 * out_.threads),
                             tbb::make_filter<void, Token*>(tbb::filter_mode::serial_in_order, produce_step) &
                                 tbb::make_filter<Token*, Token*>(tbb::filter_mode::parallel, reconstruct_step) &
                                 tbb::make_filter<Token*, void>(tbb::filter_mode::serial_in_order, deliver_step));
    });
    happens_after(&produced_);
    happens_after(&delivered_);
  }

  // Throws the first failure that stopped the sequence, if any.
  void rethrow_failure() const {
    if (!failure_) return;
    if (failure_is_input_)
      throw InputError("reconstruct_sequence: frame " + std::to_string(failure_frame_) + ": " + failure_text_);
    std::rethrow_exception(failure_);
  }

 private:
  Token* produce(tbb::flow_control& fc) {
    if (next_ >= frames_ || stop_.load()) {
      fc.stop();
      return nullptr;
    }
    std::unique_ptr<Token>& slot = tokens_[static_cast<size_t>(next_)];
    slot = std::make_unique<Token>();
    slot->index = next_++;
    return slot.get();
  }

  Token* reconstruct(Token* t) {
    if (stop_.load()) return t;
    reconstruct_token(*t, scene_of_, options_, seq_);
    return t;
  }

  // serial_in_order: frames arrive here in index order, so the first failure seen is the lowest failing frame.
  void deliver(Token* t) {
    if (failure_frame_ >= 0) return;
    if (t->failure) {
      failure_ = t->failure;
      failure_text_ = t->failure_text;
      failure_is_input_ = t->input_error;
      failure_frame_ = t->index;
      stop_.store(true);
      return;
    }
    if (!t->frame.error.empty()) out_.failed_frames.push_back(t->index);
    if (sink_)
      sink_(std::move(t->frame));
    else
      out_.frames.push_back(std::move(t->frame));
    ++done_;
    if (progress_) progress_(double(done_) / double(frames_));
  }

  void deliver_and_free(Token* t) {
    const size_t k = static_cast<size_t>(t->index);
    deliver(t);
    tokens_[k].reset();
  }

  const int frames_;
  const SceneOf& scene_of_;
  const ReconstructOptions& options_;
  const SequenceOptions& seq_;
  const FrameSink& sink_;
  const std::function<void(double)>& progress_;
  SequenceResult& out_;

  std::atomic<bool> stop_{false};
  int next_ = 0, done_ = 0;
  std::exception_ptr failure_;
  std::string failure_text_;
  bool failure_is_input_ = false;
  int failure_frame_ = -1;

  // The tokens in flight, owned here (slot k: frame k from produce until deliver). TBB passes plain pointers, which
  // it hands over inside the library; an owning pointer type would be copied through TBB's own buffers by header
  // code, a hand-off ThreadSanitizer cannot see. Whatever stops the pipeline, the slots free what is left.
  std::vector<std::unique_ptr<Token>> tokens_;
  char started_ = 0, produced_ = 0, delivered_ = 0;  // addresses only: the ThreadSanitizer hand-offs
};

SequenceResult run(int frames, const SceneOf& scene_of, const ReconstructOptions& options, const SequenceOptions& seq,
                   const FrameSink& sink, const std::function<void(double)>& progress) {
  validate_sequence_input(frames, seq);
  const auto t0 = Clock::now();
  SequenceResult out;
  // More threads than cores would only add tokens in flight: TBB has no more workers to give.
  const int cores = tbb::info::default_concurrency();
  tbb::task_arena arena = seq.threads == 0 ? tbb::task_arena() : tbb::task_arena(std::min(seq.threads, cores));
  arena.initialize();
  out.threads = arena.max_concurrency();
  if (frames == 0) return out;
  if (!sink) out.frames.reserve(static_cast<size_t>(frames));

  SequencePipeline pipeline(frames, scene_of, options, seq, sink, progress, out);
  pipeline.run(arena);
  pipeline.rethrow_failure();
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
      [&](int k, std::optional<Scene>&) -> const Scene& { return scenes[static_cast<size_t>(k)]; }, options, sequence,
      sink, progress);
}

}  // namespace vtrecon
