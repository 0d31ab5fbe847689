#include "app/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace micpdem {

Progress::Progress(bool enabled, std::uint64_t max_steps, double max_time)
    : enabled_(enabled),
      terminal_(::isatty(STDERR_FILENO) != 0),
      max_steps_(max_steps),
      max_time_(max_time),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

double Progress::fraction(std::uint64_t step, double time) const {
  double f = -1;
  if (max_steps_ > 0) f = static_cast<double>(step) / static_cast<double>(max_steps_);
  if (std::isfinite(max_time_)) f = std::max(f, time / max_time_);
  if (component_ && std::isfinite(component_->fraction)) f = std::max(f, component_->fraction);
  return std::min(f, 1.0);
}

void Progress::update(std::uint64_t step, double time, bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double f = fraction(step, time);
  // Terminal: refresh a few times a second. Log: a line every 10 % or every 30 s.
  const bool due = terminal_ ? since_last > 0.25
                             : (since_last > 30.0 || (f >= 0 && f - last_fraction_printed_ >= 0.1));
  if (!due && !force) return;
  last_ = now;
  const double rate = elapsed > 0 ? static_cast<double>(step) / elapsed : 0.0;
  std::string eta = "?";
  if (f > 0 && f < 1) eta = fmt::format("{:.0f} s", elapsed * (1.0 - f) / f);
  if (f >= 1) eta = "0 s";
  const bool phased = component_ && !component_->phase.empty();
  if (terminal_) {
    const int width = 30;
    const int filled = f >= 0 ? static_cast<int>(f * width) : 0;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    fmt::print(stderr, "\r[{}] {:5.1f}%  {}step {}  t = {:.4g} s  {:.0f} steps/s  ETA {}   ", bar,
               f >= 0 ? 100 * f : 0.0, phased ? component_->phase + "  " : "", step, time, rate, eta);
  } else {
    fmt::print(stderr, "progress: {}step {} t = {:.6g} s ({:.0f}%) {:.0f} steps/s ETA {}\n",
               phased ? component_->phase + ", " : "",
               step, time, f >= 0 ? 100 * f : 0.0, rate, eta);
    last_fraction_printed_ = f;
  }
  std::fflush(stderr);
}

void Progress::finish(std::uint64_t step, double time) {
  if (!enabled_) return;
  update(step, time, true);
  if (terminal_) fmt::print(stderr, "\n");
}

}  // namespace micpdem
