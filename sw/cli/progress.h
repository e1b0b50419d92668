// Progress of a long run on stderr, as a person at a terminal and a log file each want it: on a
// terminal, one line redrawn in place ("\r[#####     ] 120/300 frames, 24.0 a second, 7 s
// left, 119 valid"); otherwise (a pipe, a file, CI) a complete line at most every few seconds
// and at the end, so that a log shows the run advancing without a line a frame. The rate and
// the time left come from the wall clock since the first item; an unknown total (a video that
// does not say) shows the count and the rate only.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

namespace kpa::cli {

class Progress {
 public:
  // `unit`: what is counted, plural ("frames", "pairs"). `total` <= 0: unknown. Runs of fewer
  // than `min_total` items (known total) print nothing. The interval between lines when
  // stderr is not a terminal is 5 s, or KPACCEL_PROGRESS_SECONDS (seconds, >= 0) when set.
  Progress(std::string unit, int total, int min_total = 20);
  // `done` items so far; `detail` is appended ("119 valid").
  void Update(int done, const std::string& detail = "");
  // The last line (a newline after the terminal's line); called by the destructor if not
  // before.
  void Finish();
  ~Progress();

 private:
  std::string Line(int done, const std::string& detail) const;

  std::string unit_;
  int total_;
  bool quiet_, tty_, finished_ = false;
  double interval_s_;
  int last_done_ = -1;
  std::string last_detail_;
  std::chrono::steady_clock::time_point start_, last_print_;
  bool printed_ = false;
};

namespace progress_detail {

inline std::string Duration(double s) {
  char b[32];
  if (s < 60)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 3600)
    std::snprintf(b, sizeof b, "%d min %02d s", int(s) / 60, int(s) % 60);
  else
    std::snprintf(b, sizeof b, "%d h %02d min", int(s) / 3600, int(s) / 60 % 60);
  return b;
}

}  // namespace progress_detail

inline Progress::Progress(std::string unit, int total, int min_total)
    : unit_(std::move(unit)),
      total_(total),
      quiet_(total > 0 && total < min_total),
      tty_(::isatty(2) != 0),
      interval_s_(5),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {
  if (const char* env = std::getenv("KPACCEL_PROGRESS_SECONDS")) {
    char* end = nullptr;
    const double v = std::strtod(env, &end);
    if (end != env && *end == '\0' && v >= 0) interval_s_ = v;
  }
}

inline std::string Progress::Line(int done, const std::string& detail) const {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string line;
  char b[160];
  if (tty_ && total_ > 0) {
    const int w = 30, fill = std::min(w, w * done / total_);
    line = "[" + std::string(fill, '#') + std::string(w - fill, ' ') + "] ";
  }
  if (total_ > 0)
    std::snprintf(b, sizeof b, "%d/%d %s", done, total_, unit_.c_str());
  else
    std::snprintf(b, sizeof b, "%d %s", done, unit_.c_str());
  line += b;
  if (done > 0 && s > 0) {
    const double rate = done / s;
    std::snprintf(b, sizeof b, ", %.1f a second", rate);
    line += b;
    if (total_ > 0 && done < total_)
      line += ", " + progress_detail::Duration((total_ - done) / rate) + " left";
    if (total_ > 0 && done >= total_) line += ", " + progress_detail::Duration(s);
  }
  if (!detail.empty()) line += ", " + detail;
  return line;
}

inline void Progress::Update(int done, const std::string& detail) {
  last_done_ = done;
  last_detail_ = detail;
  if (quiet_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (tty_) {
    if (since < 0.1 && !(total_ > 0 && done >= total_)) return;  // redraws at most 10 a second
    std::fprintf(stderr, "\r%s\033[K", Line(done, detail).c_str());
  } else {
    if (since < interval_s_) return;
    std::fprintf(stderr, "%s\n", Line(done, detail).c_str());
  }
  std::fflush(stderr);
  last_print_ = now;
  printed_ = true;
}

inline void Progress::Finish() {
  if (finished_) return;
  finished_ = true;
  if (quiet_ || last_done_ < 0) return;
  if (tty_)
    std::fprintf(stderr, "\r%s\033[K\n", Line(last_done_, last_detail_).c_str());
  else
    std::fprintf(stderr, "%s\n", Line(last_done_, last_detail_).c_str());
  std::fflush(stderr);
}

inline Progress::~Progress() {
  Finish();
}

}  // namespace kpa::cli
