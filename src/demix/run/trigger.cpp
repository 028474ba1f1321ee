#include "demix/run/trigger.hpp"

#include <algorithm>
#include <cmath>

#include "demix/run/stop_signal.hpp"

namespace demix {

Trigger Trigger::always() {
  return Trigger(Kind::kAlways);
}

Trigger Trigger::never() {
  return Trigger(Kind::kNever);
}

Trigger Trigger::periodic(std::uint64_t n) {
  if (n == 0) return never();
  Trigger t(Kind::kPeriodic);
  t.period_ = n;
  return t;
}

Trigger Trigger::on(std::vector<std::uint64_t> steps) {
  Trigger t(Kind::kOn);
  std::sort(steps.begin(), steps.end());
  t.steps_ = std::move(steps);
  return t;
}

Trigger Trigger::start() {
  return Trigger(Kind::kStart);
}

Trigger Trigger::last() {
  return Trigger(Kind::kLast);
}

Trigger Trigger::stop_requested() {
  return Trigger(Kind::kStopRequested);
}

Trigger Trigger::wall_clock(double seconds) {
  Trigger t(Kind::kWallClock);
  t.interval_ = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(std::max(0.0, seconds)));
  return t;
}

Trigger Trigger::combine(Kind k, Trigger a, Trigger b) {
  Trigger t(k);
  t.parts_.push_back(std::move(a));
  t.parts_.push_back(std::move(b));
  return t;
}

Trigger operator|(Trigger a, Trigger b) {
  return Trigger::combine(Trigger::Kind::kOr, std::move(a), std::move(b));
}

Trigger operator&(Trigger a, Trigger b) {
  return Trigger::combine(Trigger::Kind::kAnd, std::move(a), std::move(b));
}

Trigger operator!(Trigger a) {
  Trigger t(Trigger::Kind::kNot);
  t.parts_.push_back(std::move(a));
  return t;
}

bool Trigger::operator()(const StepInfo& s) {
  switch (kind_) {
    case Kind::kAlways:
      return true;
    case Kind::kNever:
      return false;
    case Kind::kPeriodic:
      return s.step % period_ == 0;
    case Kind::kOn:
      while (next_ < steps_.size() && steps_[next_] < s.step)
        ++next_;
      return next_ < steps_.size() && steps_[next_] == s.step;
    case Kind::kStart:
      return s.step == 0;
    case Kind::kLast:
      return s.last;
    case Kind::kStopRequested:
      return stop_signal() != 0;
    case Kind::kWallClock: {
      const auto now = std::chrono::steady_clock::now();
      if (now < due_) return false;
      due_ = now + interval_;
      return true;
    }
    case Kind::kOr:
      return parts_[0](s) || parts_[1](s);
    case Kind::kAnd:
      return parts_[0](s) && parts_[1](s);
    case Kind::kNot:
      return !parts_[0](s);
  }
  return false;
}

std::uint64_t Trigger::next_from(std::uint64_t step) const {
  switch (kind_) {
    case Kind::kAlways:
      return step;
    case Kind::kPeriodic:
      return (step + period_ - 1) / period_ * period_;
    case Kind::kOn: {
      const auto it = std::lower_bound(steps_.begin() + std::ptrdiff_t(next_), steps_.end(), step);
      return it == steps_.end() ? kNotScheduled : *it;
    }
    case Kind::kStart:
      return step == 0 ? 0 : kNotScheduled;
    case Kind::kNever:
    case Kind::kLast:
    case Kind::kStopRequested:
    case Kind::kWallClock:
      return kNotScheduled;
    case Kind::kOr:
      return std::min(parts_[0].next_from(step), parts_[1].next_from(step));
    case Kind::kAnd:  // not before both may fire
      return std::max(parts_[0].next_from(step), parts_[1].next_from(step));
    case Kind::kNot:  // whenever its part does not fire
      return step;
  }
  return step;
}

std::uint64_t steps_in(double seconds, double dt) {
  return std::max<std::uint64_t>(1, std::uint64_t(std::llround(seconds / dt)));
}

}  // namespace demix
