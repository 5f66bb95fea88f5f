#include "app/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

#include "core/log.hpp"

namespace mpspd {

namespace {
std::string clock_text(double s) {
  if (!(s >= 0) || s > 1e7) return "--:--:--";
  const long v = long(s + 0.5);
  return fmt::format("{:02d}:{:02d}:{:02d}", v / 3600, (v / 60) % 60, v % 60);
}
}  // namespace

void Progress::start(double t0, double t_end, std::int64_t step0, bool enabled) {
  enabled_ = enabled;
  tty_ = isatty(fileno(stdout));
  t0_ = t0, t_end_ = t_end, step0_ = step0;
  start_ = last_ = clock::now();
}

void Progress::update(double t, std::int64_t step, double dt, bool force) {
  if (!enabled_) return;
  const auto now = clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (!force && since < (tty_ ? 0.25 : 10.0)) return;
  last_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double rate = wall > 0 ? double(step - step0_) / wall : 0;
  const double frac = (t - t0_) / (t_end_ - t0_);
  const double left = frac > 0 ? wall * (1 - frac) / frac : -1;
  const std::string line =
      fmt::format("t = {:.4g} / {:.4g} s ({:5.1f} %)  step {}  dt {:.3e} s  {:.1f} steps/s  left {}", t, t_end_,
                  100 * frac, step, dt, rate, clock_text(left));
  if (tty_) {
    std::printf("\r\033[K%s", line.c_str());
    std::fflush(stdout);
    shown_ = true;
    Log::instance().set_progress_active(true);
  } else {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }
}

void Progress::finish() {
  if (shown_) std::printf("\n"), std::fflush(stdout);
  shown_ = false;
  Log::instance().set_progress_active(false);
}

}  // namespace mpspd
