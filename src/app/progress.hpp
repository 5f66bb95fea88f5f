#pragma once
// The progress line: simulated time of end time, step, dt, steps/s and the
// estimated time left. On a terminal it is one line refreshed in place (at most
// 4 times a second); otherwise (a log, CI) a plain line every 10 s.
#include <chrono>
#include <cstdint>

namespace mpspd {

class Progress {
 public:
  void start(double t0, double t_end, std::int64_t step0, bool enabled);
  void update(double t, std::int64_t step, double dt, bool force = false);
  void finish();

 private:
  using clock = std::chrono::steady_clock;
  bool enabled_ = false, tty_ = false, shown_ = false;
  double t0_ = 0, t_end_ = 0;
  std::int64_t step0_ = 0;
  clock::time_point start_, last_;
};

}  // namespace mpspd
