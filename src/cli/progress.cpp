#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace crownsph::cli {

ProgressDisplay::ProgressDisplay() : tty_(isatty(fileno(stderr)) != 0) {}

void ProgressDisplay::update(const Progress& p) {
  if (!started_) {  // rate and ETA count from here: a resumed run starts at t > 0
    started_ = true;
    start_ = p;
  }
  const double interval = tty_ ? 0.2 : 5.0;
  if (p.wall_seconds - last_print_ < interval) return;
  last_print_ = p.wall_seconds;
  const double frac = p.end_time > 0 ? p.t / p.end_time : 1.0;
  const double wall = p.wall_seconds - start_.wall_seconds, done = p.t - start_.t;
  const double rate = wall > 0 ? static_cast<double>(p.steps - start_.steps) / wall : 0.0;
  const double eta = done > 0 ? wall * (p.end_time - p.t) / done : 0.0;
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(frac * kWidth);
    std::fprintf(stderr,
                 "\r[%-*.*s] %5.1f%%  t = %.4g / %.4g s  %ld steps  %.0f steps/s  ETA %.0f s   ",
                 kWidth, filled, "##############################", 100 * frac, p.t, p.end_time,
                 p.steps, rate, eta);
  } else {
    std::fprintf(stderr,
                 "progress: %5.1f%%  t = %.4g / %.4g s  %ld steps  %.0f steps/s  ETA %.0f s\n",
                 100 * frac, p.t, p.end_time, p.steps, rate, eta);
  }
  printed_ = true;
}

void ProgressDisplay::note(const std::string& msg) {
  std::fprintf(stderr, "%snote: %s\n", tty_ && printed_ ? "\r\033[K" : "", msg.c_str());
  last_print_ = -1e9;
}

void ProgressDisplay::finish() {
  if (tty_ && printed_) std::fprintf(stderr, "\n");
}

}  // namespace crownsph::cli
