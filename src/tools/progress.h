// A frame counter for the offline tools: on an interactive terminal (the log is std::cerr and
// stderr is a tty) it redraws "<what>: k / n frames (p %)" at most 5 times a second and ends the
// line when done; otherwise (tests, files, pipes) it prints nothing.
#pragma once

#include <chrono>
#include <cstddef>
#include <iosfwd>
#include <string>

namespace rtmsk::tools::detail {

class Progress {
 public:
  Progress(std::ostream& log, std::string what, size_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void step();
  /// Ends the line (the destructor does it too); call before printing anything else.
  void finish();

 private:
  void draw();
  std::ostream* out_ = nullptr;  // null: silent
  std::string what_;
  size_t total_ = 0, done_ = 0;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace rtmsk::tools::detail
