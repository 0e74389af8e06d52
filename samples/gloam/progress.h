#pragma once
// A progress line on stderr: runs done / total, elapsed, estimated time left. On a terminal
// the line is rewritten with '\r' and ended with a newline; otherwise one line per run.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace gloam::cli {

class Progress {
 public:
  explicit Progress(size_t total)
      : total_(total), tty_(isatty(2) != 0), start_(std::chrono::steady_clock::now()) {}
  ~Progress() { finish(); }
  void step(const std::string& what) {
    ++done_;
    const double elapsed = seconds();
    const double left = done_ ? elapsed / double(done_) * double(total_ - done_) : 0.0;
    char line[256];
    std::snprintf(line, sizeof line, "[%zu/%zu] %s elapsed, ~%s left  %s", done_, total_,
                  clock(elapsed).c_str(), clock(left).c_str(), what.c_str());
    if (tty_) {
      std::fprintf(stderr, "\r%-100.100s", line);
      open_ = true;
    } else {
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
  size_t total_, done_ = 0;
  bool tty_, open_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace gloam::cli
