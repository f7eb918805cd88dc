#pragma once
// A progress bar on stderr, drawn only when stderr is a terminal and the work has run for more than a second.
// Algorithms never draw: they accept a std::function<void(double fraction)>, and the tool passes this bar's update.
#include <chrono>
#include <string>

namespace vtrecon::tool {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  void update(double fraction);  // 0..1
  void finish();

 private:
  std::string label_;
  std::chrono::steady_clock::time_point start_;
  bool tty_ = false, drawn_ = false;
  int last_percent_ = -1;
};

}  // namespace vtrecon::tool

namespace vtrecon::tool {

// A frame counter on stderr for long sequences: "label [####      ] 12/30 frames, 1 failed, ETA 8 s". Drawn only on
// a terminal; otherwise a log line every 10 % so that batch logs still show progress.
class FrameProgress {
 public:
  FrameProgress(std::string label, int total);
  ~FrameProgress();
  void update(int done, int failed);
  void finish();

 private:
  std::string label_;
  int total_ = 0, last_decile_ = -1;
  std::chrono::steady_clock::time_point start_;
  bool tty_ = false, drawn_ = false;
};

}  // namespace vtrecon::tool
