#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace vtrecon::tool {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), start_(std::chrono::steady_clock::now()), tty_(isatty(STDERR_FILENO) == 1) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double fraction) {
  if (!tty_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (elapsed < 1.0 && !drawn_) return;
  const int percent = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100.0);
  if (percent == last_percent_) return;
  last_percent_ = percent;
  const int width = 30, filled = percent * width / 100;
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% %5.1fs", label_.c_str(), filled, "##############################",
               width - filled, "", percent, elapsed);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (drawn_) {
    std::fprintf(stderr, "\n");
    drawn_ = false;
  }
}

}  // namespace vtrecon::tool

namespace vtrecon::tool {

FrameProgress::FrameProgress(std::string label, int total)
    : label_(std::move(label)), total_(total), start_(std::chrono::steady_clock::now()),
      tty_(isatty(STDERR_FILENO) == 1) {}

FrameProgress::~FrameProgress() { finish(); }

void FrameProgress::update(int done, int failed) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = done > 0 ? elapsed / done * (total_ - done) : 0.0;
  if (!tty_) {
    const int decile = total_ > 0 ? done * 10 / total_ : 10;
    if (decile == last_decile_) return;
    last_decile_ = decile;
    std::fprintf(stderr, "%s: %d/%d frames, %d failed, %.1f s, ETA %.0f s\n", label_.c_str(), done, total_, failed,
                 elapsed, eta);
    return;
  }
  const int width = 30, filled = total_ > 0 ? done * width / total_ : width;
  std::fprintf(stderr, "\r%s [%.*s%*s] %d/%d frames, %d failed, %.1f s, ETA %.0f s   ", label_.c_str(), filled,
               "##############################", width - filled, "", done, total_, failed, elapsed, eta);
  std::fflush(stderr);
  drawn_ = true;
}

void FrameProgress::finish() {
  if (drawn_) {
    std::fprintf(stderr, "\n");
    drawn_ = false;
  }
}

}  // namespace vtrecon::tool
