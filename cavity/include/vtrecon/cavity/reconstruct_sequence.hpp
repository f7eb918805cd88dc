#pragma once
// Many frames of a moving tract, reconstructed in parallel (issue 9). reconstruct_frame is a pure function of the
// scene and the options, so frames are independent: each worker builds the BVH of its frame and runs
// reconstruct_frame on it. The frames run on a TBB task arena of `threads` threads (Embree's BVH build, which also
// uses TBB, runs inside the same arena, so `threads = 1` really is one thread). Results come out in frame order
// and are identical to a single-threaded run: no frame sees another frame's data, and each frame's BVH is built
// from its own scene (never refitted from a previous frame's, whose state would depend on the schedule).
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/mesh/scene.hpp>

namespace vtrecon {

struct SequenceOptions {
  // Worker threads; 0 = every core TBB sees; more than the cores are capped at the core count. The frames in flight
  // at once are at most 2 * threads, so the memory held is bounded by that many scenes and results whatever the
  // sequence's length.
  int threads = 1;
  // FrameResult::slices (every articulator's cut on every plane) are the bulk of a result and rarely needed once the
  // sections exist: dropped unless asked for.
  bool keep_slices = false;
  // Wall-clock seconds per frame, from the moment the frame's scene is requested (loading and BVH build included);
  // 0 = none (the default: a frame's time depends on the scene and the machine, so only the caller can set a
  // sensible bound). > 0: each frame gets its own ReconstructOptions::deadline, checked after loading, after the
  // BVH build and at reconstruct_frame's stage boundaries; a frame past it fails with its TimeLimitError message
  // (a RunError: recorded, the others go on). 0 leaves options.deadline as the caller set it.
  double frame_time_limit_s = 0;
  // How frames are named in those messages: frame i is "frame <frame_numbers[i]>" (a caller running a subset, e.g.
  // the frames a resume left, passes their own numbers); empty: "frame i".
  std::vector<int> frame_numbers;
};

struct SequenceFrame {
  int index = 0;
  FrameResult result;     // empty when `error` is set
  std::string error;      // the RunError of a frame that could not be reconstructed (the others go on)
  double bvh_seconds = 0; // also in result.times.bvh; result.times.total is the frame without the BVH build
};

struct SequenceResult {
  std::vector<SequenceFrame> frames;  // in frame order (empty when a sink received them)
  std::vector<int> failed_frames;     // frames whose `error` is set
  int threads = 1;                    // the arena's concurrency (threads after the cap, or the core count for 0)
  double seconds = 0;                 // wall time of the whole sequence
  double frames_per_second = 0;
};

// Produces the scene of frame k. Called concurrently from several threads (for different k): it must not touch
// shared mutable state without its own locking. Frames may be requested out of order.
using FrameSource = std::function<Scene(int frame)>;
// Receives the finished frames one at a time, in frame order, from one thread at a time (never concurrently).
using FrameSink = std::function<void(SequenceFrame&& frame)>;

// Reconstructs frames 0..frames-1 of `source`. With a sink, each frame is handed over as soon as it and every
// earlier frame are done, and SequenceResult::frames stays empty; without one, the frames are returned. A frame
// whose source or reconstruction throws RunError is recorded with its message and the others go on; an InputError
// (bad options, a source that cannot produce the frame) stops the sequence and is rethrown naming the frame; any
// other exception (from the source, the sink or `progress`) stops it and propagates as it is. `progress` (optional)
// receives the fraction of frames done, one call at a time, like the sink. Throws InputError for frames < 0 or
// threads < 0.
SequenceResult reconstruct_sequence(int frames, const FrameSource& source, const ReconstructOptions& options,
                                    const SequenceOptions& sequence = {}, const FrameSink& sink = {},
                                    const std::function<void(double)>& progress = {});

// The same over scenes already in memory (scenes[k] is frame k).
SequenceResult reconstruct_sequence(std::span<const Scene> scenes, const ReconstructOptions& options,
                                    const SequenceOptions& sequence = {}, const FrameSink& sink = {},
                                    const std::function<void(double)>& progress = {});

}  // namespace vtrecon
