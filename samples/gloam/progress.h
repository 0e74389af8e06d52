#pragma once
// A progress line on stderr: runs done / total, elapsed, estimated time left. On a terminal
// the line is rewritten with '\r' and ended with a newline; otherwise one line per run.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

namespace gloam::cli {

class Progress {
 public:
  explicit Progress(size_t total)
      : total_(total), tty_(isatty(2) != 0), start_(std::chrono::steady_clock::now()) {}
  ~Progress() { finish(); }
  // `runsDone` may be fractional (a run's frames are spread over its cell); the line shows
  // whole runs, the estimate uses the fraction.
  void update(double runsDone, const std::string& what) {
    const double elapsed = seconds();
    const double left =
        runsDone > 0 ? elapsed / runsDone * std::max(0.0, double(total_) - runsDone) : 0.0;
    const size_t whole = size_t(runsDone + 1e-9);
    char line[256];
    std::snprintf(line, sizeof line, "[%zu/%zu runs] %s elapsed, ~%s left  %s", whole, total_,
                  clock(elapsed).c_str(), clock(left).c_str(), what.c_str());
    if (tty_) {
      std::fprintf(stderr, "\r%-110.110s", line);
      open_ = true;
    } else if (whole > printed_) {  // not a terminal: one line per finished run
      printed_ = whole;
      std::fprintf(stderr, "%s\n", line);
    }
    std::fflush(stderr);
  }
  void finish() {
    if (open_) std::fprintf(stderr, "\n");
    open_ = false;
  }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  static std::string clock(double s) {
    char buf[32];
    const long t = long(s + 0.5);
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
    return buf;
  }
  size_t total_, printed_ = 0;
  bool tty_, open_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace gloam::cli
