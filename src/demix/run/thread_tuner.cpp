#include "demix/run/thread_tuner.hpp"

#include <algorithm>

namespace demix {

ThreadTuner::ThreadTuner(int max_threads) : ThreadTuner(max_threads, Options{}) {}

ThreadTuner::ThreadTuner(int max_threads, Options options)
    : opt_(options),
      max_(std::max(1, max_threads)),
      current_(1),
      rate_(std::size_t(max_), 0.0),
      chosen_(max_),
      interval_(options.first_interval) {}

void ThreadTuner::start_window(std::uint64_t steps, double wall) {
  w_steps_ = steps;
  w_wall_ = wall;
}

int ThreadTuner::best() const {
  int b = chosen_;
  for (int c = 1; c <= max_; ++c)
    if (rate_[std::size_t(c - 1)] > (1.0 + opt_.margin) * rate_[std::size_t(b - 1)]) b = c;
  return b;
}

double ThreadTuner::best_other_rate() const {
  double r = 0.0;
  for (int c = 1; c <= max_; ++c)
    if (c != current_) r = std::max(r, rate_[std::size_t(c - 1)]);
  return r;
}

void ThreadTuner::finish_probe_round(double wall) {
  const int b = best();
  if (b == chosen_) {
    interval_ = std::min(2.0 * interval_, opt_.max_interval);
  } else {
    interval_ = opt_.first_interval;
    ++switches_;
  }
  chosen_ = current_ = b;
  mode_ = Mode::kExploit;
  next_round_ = wall + interval_;
}

int ThreadTuner::update(std::uint64_t steps, double wall) {
  if (max_ <= 1) return current_;
  if (!started_) {
    // The first round: one thread first, then each larger count.
    started_ = true;
    for (int c = max_; c > 1; --c)
      to_probe_.push_back(c);
    start_window(steps, wall);
    return current_;
  }
  const double dw = wall - w_wall_;
  if (steps - w_steps_ < opt_.min_steps) return current_;
  const double rate = double(steps - w_steps_) / dw;
  const bool losing =
      mode_ == Mode::kProbe && dw >= opt_.early_window && rate < opt_.give_up * best_other_rate();
  if (dw < opt_.window && !losing) return current_;
  const double before = rate_[std::size_t(current_ - 1)];
  rate_[std::size_t(current_ - 1)] = rate;
  if (mode_ == Mode::kProbe) {
    if (to_probe_.empty()) {
      finish_probe_round(wall);
    } else {
      current_ = to_probe_.back();
      to_probe_.pop_back();
    }
  } else {
    const bool dropped = rate < (1.0 - opt_.drop) * before;
    if (dropped) interval_ = opt_.first_interval;
    if (dropped || wall >= next_round_) {
      // A probe round: every other count, then back to the best.
      mode_ = Mode::kProbe;
      for (int c = max_; c >= 1; --c)
        if (c != chosen_) to_probe_.push_back(c);
      current_ = to_probe_.back();
      to_probe_.pop_back();
    }
  }
  start_window(steps, wall);
  return current_;
}

}  // namespace demix
