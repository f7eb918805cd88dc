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
