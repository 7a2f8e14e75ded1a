// The one interface every controller implements, and what it sees and returns.
//
// A controller sees only what a car measures (docs/controller.md, "What a controller sees"): vx, r,
// ax, ay, the four wheel speeds and the driver's steering angle. `truth` carries the plant's hidden
// values (sideslip, tire forces, friction) for observer tests and for ablations that are explicitly
// configured to use the truth; a controller must not read it otherwise.
#pragma once

#include <array>
#include <limits>
#include <string>

#include "model/state.h"
#include "model/vehicle_params.h"

namespace yawlab {

inline constexpr double kNotApplicable = std::numeric_limits<double>::quiet_NaN();

struct PlantTruth {
  double beta_rad = 0;
  double beta_dot_radps = 0;
  double vy_mps = 0;
  std::array<double, kNumWheels> mu{};
  std::array<double, kNumWheels> normal_load_N{};
  std::array<double, kNumWheels> slip_ratio{};
  std::array<double, kNumWheels> tan_slip_angle{};
  std::array<double, kNumWheels> lateral_force_N{};       // lagged F_s, wheel frame
  std::array<double, kNumWheels> longitudinal_force_N{};  // F_t, wheel frame
};

struct Measurement {
  double t_s = 0;
  double vx_mps = 0;
  double yaw_rate_radps = 0;
  double ax_mps2 = 0;
  double ay_mps2 = 0;
  std::array<double, kNumWheels> omega_radps{};
  double steer_sw_deg = 0;      // driver's steering-wheel angle
  double delta_driver_rad = 0;  // driver's road-wheel angle (steer_sw / ratio)
  PlantTruth truth;             // not a measurement: see the header comment
};

// What a controller asks of the actuators: an AFS road-wheel correction (rad, added to the driver's
// angle on both front wheels) and four brake torque magnitudes (N*m, >= 0).
struct ActuatorCommand {
  double afs_rad = 0;
  std::array<double, kNumWheels> brake_torque_Nm{};
};

// What the simulator logs at every controller sample. kNotApplicable (NaN) marks a value the
// controller does not have; writers print it as an empty cell, never as "nan".
struct ControllerDiagnostics {
  double s1 = kNotApplicable;         // sideslip sliding surface, rad
  double s2 = kNotApplicable;         // yaw-rate sliding surface, rad/s
  double chi = kNotApplicable;        // phase-plane stability index (eq. 50)
  double rho = kNotApplicable;        // AFS/DYC coordination weight (eq. 51)
  double u1_N = kNotApplicable;       // corrective front lateral force
  double u2_Nm = kNotApplicable;      // corrective yaw moment
  double mz_cmd_Nm = kNotApplicable;  // yaw moment sent to the lower layer
  std::array<double, kNumWheels> lambda_d{kNotApplicable, kNotApplicable, kNotApplicable,
                                          kNotApplicable};  // desired slip per braked wheel
  double beta_est_rad = kNotApplicable;                     // observer's sideslip
  double beta_dot_est_radps = kNotApplicable;
  double mu_belief = kNotApplicable;              // the friction the controller believes
  double yaw_rate_target_radps = kNotApplicable;  // what S2 tracks (r_d, less the sideslip term)
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string Name() const = 0;
  // Called once before a run, with the nominal vehicle parameters: the controller's model of the
  // car (a scenario's `vehicle`, not its plant). A program of its own can create a controller from
  // its file (control/io/controller_io.h) and reset it from a vehicle file.
  virtual void Reset(const VehicleParamsd& nominal) = 0;
  // One sample: the command to hold until the next sample, and the diagnostics to log.
  virtual ActuatorCommand Step(const Measurement& measurement, double dt_s,
                               ControllerDiagnostics* diagnostics) = 0;
  // What the actuators actually applied after saturation (for anti-windup); default: ignored.
  virtual void Applied(const ActuatorCommand& applied) {}
};

// The uncontrolled car: no AFS, no brakes.
class NoController final : public Controller {
 public:
  std::string Name() const override { return "none"; }
  void Reset(const VehicleParamsd&) override {}
  ActuatorCommand Step(const Measurement&, double, ControllerDiagnostics*) override { return {}; }
};

}  // namespace yawlab
