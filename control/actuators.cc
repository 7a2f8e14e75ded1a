#include "control/actuators.h"

#include <algorithm>
#include <cmath>

namespace yawlab {
namespace {
// Clamps `target` into [lo, hi], then moves `current` toward it by at most max_step.
double Slew(double current, double target, double lo, double hi, double max_step) {
  if (!std::isfinite(target)) target = current;  // a NaN command holds the actuator
  target = std::clamp(target, lo, hi);
  return current + std::clamp(target - current, -max_step, max_step);
}
}  // namespace

const ActuatorCommand& ActuatorModel::Apply(const ActuatorCommand& command, double dt_s) {
  applied_.afs_rad = Slew(applied_.afs_rad, command.afs_rad, -limits_.afs_max_rad,
                          limits_.afs_max_rad, limits_.afs_rate_max_radps * dt_s);
  for (int i = 0; i < kNumWheels; ++i) {
    applied_.brake_torque_Nm[i] =
        Slew(applied_.brake_torque_Nm[i], command.brake_torque_Nm[i], 0.0, limits_.brake_max_Nm,
             limits_.brake_rate_max_Nm_per_s * dt_s);
  }
  return applied_;
}

}  // namespace yawlab
