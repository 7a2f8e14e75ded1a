// The fit options of the AV-21 worked example (docs/fit.md), shared by its test
// (tests/tuning/fit_av21_test.cc) and its benchmark (bench/fit_bench.cc, BM_FitAv21): the
// command's --free, --segments and --max-step-s. The yaw inertia stays at the vehicle file's
// 1000 kg*m^2: freed, it trades against the steering delay and the stiffnesses (150 with a delay,
// 11600-20000 without; docs/fit.md).
#pragma once

#include "tuning/fit.h"

namespace yawlab {

inline FitOptions Av21FitOptions() {
  FitOptions o;
  o.free = {"front_cornering_stiffness_N_per_rad", "rear_cornering_stiffness_N_per_rad",
            "steering_delay_s"};
  o.segments = 1;
  o.max_step_s = 0.01;
  o.progress = false;
  return o;
}

}  // namespace yawlab
