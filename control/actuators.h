// Actuator models: the AFS motor and the four brakes, with range and rate limits
// (docs/controller.md, "What a controller sees"). Saturation happens here, on the plant side; the
// controller is told what was applied.
#pragma once

#include "control/controller.h"
#include "model/units.h"

namespace yawlab {

struct ActuatorLimits {
  double afs_max_rad = 5.0 * kDegToRad;          // |AFS correction|, road wheel
  double afs_rate_max_radps = 40.0 * kDegToRad;  // AFS slew rate
  double brake_max_Nm = 2000.0;                  // per wheel
  double brake_rate_max_Nm_per_s = 20000.0;      // per wheel
};

class ActuatorModel {
 public:
  explicit ActuatorModel(const ActuatorLimits& limits = {}) : limits_(limits) {}
  void Reset() { applied_ = {}; }
  // Moves the actuators toward `command` over one controller sample of length dt_s and returns
  // what they now apply (held until the next sample).
  const ActuatorCommand& Apply(const ActuatorCommand& command, double dt_s);
  const ActuatorCommand& applied() const { return applied_; }
  const ActuatorLimits& limits() const { return limits_; }

 private:
  ActuatorLimits limits_;
  ActuatorCommand applied_;
};

}  // namespace yawlab
