#include "progress.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>

namespace rtmsk::tools::detail {

Progress::Progress(std::ostream& log, std::string what, size_t total)
    : what_(std::move(what)), total_(total), last_(std::chrono::steady_clock::now()) {
  if (&log == &std::cerr && ::isatty(STDERR_FILENO)) out_ = &log;
}

Progress::~Progress() { finish(); }

void Progress::finish() {
  if (!out_ || done_ == 0) return;
  draw();
  *out_ << "\n";
  out_ = nullptr;
}

void Progress::step() {
  ++done_;
  if (!out_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  draw();
}

void Progress::draw() {
  char pct[16];
  std::snprintf(pct, sizeof pct, "%3.0f", total_ ? 100.0 * done_ / total_ : 100.0);
  *out_ << "\r" << what_ << ": " << done_ << " / " << total_ << " frames (" << pct << " %)"
        << std::flush;
}

}  // namespace rtmsk::tools::detail
