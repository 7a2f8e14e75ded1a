// The fit options of the AV-21 worked example (docs/fit.md), shared by its test
// (tests/tuning/fit_av21_test.cc) and its benchmark (bench/fit_bench.cc, BM_FitAv21): the
// command's --free, --segments, --max-step-s, --mu and --no-brakes. The yaw inertia stays at the
// vehicle file's 600 kg*m^2 (docs/fit.md: the profile of the cost over Iz).
//
// --mu 1.5: the friction of racing slicks on dry asphalt (the fit's upper bound). Dugoff's
// lateral force is linear only up to half of mu*F_z; at the default mu = 1 the inner rear tire
// of this 790 kg car leaves that range at about 0.4 g of cornering with 0.5 g of braking, which
// putnam_300_360s has, while the car's yaw response shows no such saturation (docs/fit.md).
//
// --no-brakes: where the logged speed falls, the wheels roll along instead of braking. Braking
// the steered front wheels at the deceleration the speed's slope implies (up to 6 m/s^2, 2-4
// times the logged ax) gives their longitudinal force a lateral component (F_x*sin(delta)) that
// turns the model where the car does not turn: the yaw-rate residual of the hardest trail braking
// of putnam_300_360s is three times the linear bicycle's (docs/fit.md).
#pragma once

#include "tuning/fit.h"

namespace yawlab {

inline constexpr double kAv21Friction = 1.5;

inline FitOptions Av21FitOptions() {
  FitOptions o;
  o.free = {"front_cornering_stiffness_N_per_rad", "rear_cornering_stiffness_N_per_rad",
            "steering_delay_s"};
  o.segments = 1;
  o.max_step_s = 0.01;
  o.friction_coefficient = kAv21Friction;
  o.prescribed_brakes = false;
  o.progress = false;
  return o;
}

}  // namespace yawlab
