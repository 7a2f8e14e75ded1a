// The steering actuator's transport delay (VehicleParams::steering_delay_s) on a command that is
// known only as it happens (a controller's AFS angle, a closed-loop driver's steer): a history of
// (time, value) samples, each held until the next, read at t - delay. A command that is a known
// function of time (a steering profile, a log's steering column) is simply evaluated at t - delay.
// Before the first sample the first value holds (the car has been going straight).
#pragma once

#include <deque>
#include <utility>

namespace yawlab {

class SteeringDelayLine {
 public:
  explicit SteeringDelayLine(double delay_s) : delay_s_(delay_s) {}

  // Records the command from t_s on; times must not decrease.
  void Push(double t_s, double value) {
    samples_.emplace_back(t_s, value);
    // Samples older than the one held at the oldest time still asked for are no longer needed.
    while (samples_.size() > 2 && samples_[1].first <= t_s - delay_s_ - kKeep_s) {
      samples_.pop_front();
    }
  }

  // The command in force at t_s - delay.
  double Delayed(double t_s) const {
    if (samples_.empty()) return 0.0;
    const double when = t_s - delay_s_;
    for (auto it = samples_.rbegin(); it != samples_.rend(); ++it) {
      if (it->first <= when) return it->second;
    }
    return samples_.front().second;
  }

 private:
  static constexpr double kKeep_s = 1.0;  // margin for RK4 stage times behind the newest sample
  double delay_s_;
  std::deque<std::pair<double, double>> samples_;
};

}  // namespace yawlab
