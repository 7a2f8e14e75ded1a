// Data checks before a fit (`yawlab fit`, exit 2 when one fails): a trace in the wrong units or
// sign convention gives a confident, wrong fit (a log in km/h, deg/s and g fitted C = 1280 N/rad),
// so its kinematics are checked first, in yawlab's units (SI, the unit in the column name) and
// signs (SAE: x forward, y right; positive steer, yaw rate and ay turn right).
//
// Two measured ratios, each of signals smoothed by a centred +-0.25 s moving average (the same
// linear filter on both sides keeps a ratio and removes the quick transients), least squares over
// the rows where it is informative:
// - A (needs ay_mps2, yaw_rate_radps, vx_mps): ay / (vx*r + dvy/dt) over rows with
//   |vx*r + dvy/dt| > 0.5 m/s^2 (vy from `vy_mps`, else vx*tan(beta_rad), else 0; its slope by
//   central differences over +-0.1 s). Kinematics make it 1; accepted in [0.8, 1.25] (a roll
//   angle leaks g*sin(roll) into a measured ay, bias, noise), or [0.6, 1.35] without vy (the
//   missing dvy/dt: 0.77-0.85 on the shipped chirps).
// - B (needs yaw_rate_radps, vx_mps and steering): the yaw rate over the kinematic yaw rate
//   vx*delta/l over rows where the kinematic lateral acceleration vx^2*delta/l is below 0.5 g and
//   |vx*delta/l| > 0.02 rad/s. The steady-state yaw gain 1/(1 + K*vx^2/l) and the smoothing put
//   it in [0.1, 3] for any car (0.27-0.87 on the shipped chirps and the AV-21 windows); it is
//   never negative.
// When a ratio is outside its range the checks try every combination of the usual mistakes:
// speed in km/h (x3.6) or mph (x2.237), yaw rate in deg/s (x57.3), ay in g
// (/9.81) or of the other sign, yaw rate and ay both of the other sign, steering of the other
// sign, and name the fewest that bring every
// ratio into range ("vx_mps looks like km/h: factor 3.6"), with the --map that fixes each. A
// flipped steering and flipped yaw rate and ay explain the same data (ISO 8855 has left positive,
// SAE right): both are named. Checks without enough informative rows (fewer than 20) are skipped.
#pragma once

#include <string>
#include <vector>

#include "model/vehicle_params.h"
#include "tuning/fit.h"

namespace yawlab {

struct DataCheckResult {
  bool ay_checked = false;  // check A ran
  double ay_ratio = 0;      // ay / (vx*r + dvy/dt)
  int ay_rows = 0;
  bool yaw_checked = false;  // check B ran
  double yaw_gain = 0;       // r / (vx*delta/l) at low ay
  int yaw_rows = 0;
  std::vector<std::string> problems;  // the likely mistakes, each with its factor and fix
  std::string message;                // "" when consistent, else the whole explanation
};

// The checks on one trace; `vehicle` gives the wheelbase and the steering ratio.
DataCheckResult CheckTraceKinematics(const FitTrace& trace, const VehicleParamsd& vehicle);

// Throws InputError "FILE: data check failed: ..." when CheckTraceKinematics finds a problem.
void RequireConsistentTrace(const FitTrace& trace, const VehicleParamsd& vehicle);

}  // namespace yawlab
