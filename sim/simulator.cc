#include "sim/simulator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "model/dynamics.h"
#include "model/integrator.h"
#include "model/reference_model.h"
#include "model/steering_delay.h"
#include "model/units.h"

namespace yawlab {
namespace {

constexpr double kStopSpeed_mps = 1.0;

long StepsPer(double interval_s, double dt_s) {
  const long n = std::lround(interval_s / dt_s);
  return n < 1 ? 1 : n;
}

int FirstNonFinite(const Stated& x) {
  for (int i = 0; i < kStateSize; ++i) {
    if (!std::isfinite(x[i])) return i;
  }
  return -1;
}

// Ground X of each wheel centre, for friction zones along the road.
std::array<double, kNumWheels> WheelGroundX(const Stated& x, const VehicleParamsd& p) {
  const double c = std::cos(x[kPsi]), s = std::sin(x[kPsi]);
  std::array<double, kNumWheels> out;
  for (int i = 0; i < kNumWheels; ++i) {
    const double xi = IsFront(i) ? p.cg_to_front_axle_m : -p.cg_to_rear_axle_m;
    const double yi = (IsLeft(i) ? -0.5 : 0.5) * p.track_width_m;
    out[i] = x[kX] + c * xi - s * yi;
  }
  return out;
}

// The sensors' model of a run. With biases only (every noise 0, as yawlab montecarlo's sampled
// biases often are) no noise is drawn: each draw would be multiplied by 0, so the sums are the
// same, a tenth of a run faster.
struct SensorState {
  explicit SensorState(const SensorModel& model)
      : sm(model),
        active(model.Active()),
        noise_active(model.yaw_rate_noise_radps > 0 || model.ay_noise_mps2 > 0 ||
                     model.ax_noise_mps2 > 0 || model.speed_noise_mps > 0 ||
                     model.wheel_speed_noise_radps > 0) {}
  const SensorModel& sm;
  const bool active;
  const bool noise_active;
};

// What the controller sees at a sample (the driver's steering is filled in by the caller), and
// the plant's truth beside it. One noise draw per channel in a fixed order; none at all when
// every noise is 0.
Measurement Sense(double t, const Stated& x, const VehicleOutputs<double>& out, const Inputd& u,
                  double beta, double beta_dot, const SensorState& sensors, std::mt19937_64* rng,
                  std::normal_distribution<double>* noise) {
  Measurement meas;
  meas.t_s = t;
  meas.vx_mps = x[kVx];
  meas.yaw_rate_radps = x[kR];
  meas.ax_mps2 = out.ax_mps2;
  meas.ay_mps2 = out.ay_mps2;
  for (int i = 0; i < kNumWheels; ++i) meas.omega_radps[i] = x[kOmega + i];
  if (sensors.active) {
    const SensorModel& sm = sensors.sm;
    const auto draw = [&](double sigma) {
      return sensors.noise_active ? sigma * (*noise)(*rng) : 0.0;
    };
    meas.vx_mps += draw(sm.speed_noise_mps);
    meas.yaw_rate_radps += sm.yaw_rate_bias_radps + draw(sm.yaw_rate_noise_radps);
    meas.ax_mps2 += sm.ax_bias_mps2 + draw(sm.ax_noise_mps2);
    meas.ay_mps2 += sm.ay_bias_mps2 + draw(sm.ay_noise_mps2);
    for (double& w : meas.omega_radps) w += draw(sm.wheel_speed_noise_radps);
  }
  PlantTruth& truth = meas.truth;
  truth.beta_rad = beta;
  truth.beta_dot_radps = beta_dot;
  truth.vy_mps = x[kVy];
  for (int i = 0; i < kNumWheels; ++i) {
    truth.mu[i] = u.mu[i];
    truth.normal_load_N[i] = out.wheel[i].normal_load_N;
    truth.slip_ratio[i] = out.wheel[i].slip_ratio;
    truth.tan_slip_angle[i] = out.wheel[i].tan_slip_angle;
    truth.lateral_force_N[i] = x[kFs + i];
    truth.longitudinal_force_N[i] = out.wheel[i].longitudinal_force_N;
  }
  return meas;
}

// One row of the trace (docs/file-formats.md, "trace.csv").
TraceRow Record(double t, const Stated& x, const VehicleOutputs<double>& out, const Inputd& u,
                const std::array<double, kNumWheels>& slip, double beta, double beta_dot,
                double steer_sw_deg, double delta_driver, double afs_rad,
                const ControllerDiagnostics& diagnostics, const ReferenceOutput& ref,
                double mu_nominal) {
  TraceRow row;
  row.t_s = t;
  row.steer_sw_deg = steer_sw_deg;
  row.delta_rw_rad = delta_driver + afs_rad;  // the command, undelayed
  row.vx_mps = x[kVx];
  row.vy_mps = x[kVy];
  row.yaw_rate_radps = x[kR];
  row.ax_mps2 = out.ax_mps2;
  row.ay_mps2 = out.ay_mps2;
  row.beta_rad = beta;
  row.beta_dot_radps = beta_dot;
  row.roll_rad = x[kPhi];
  for (int i = 0; i < kNumWheels; ++i) {
    row.omega_radps[i] = x[kOmega + i];
    row.brake_Nm[i] = u.brake_torque_Nm[i];
    row.slip_ratio[i] = slip[i];
    row.normal_load_N[i] = out.wheel[i].normal_load_N;
  }
  row.afs_rad = afs_rad;
  row.mz_cmd_Nm = diagnostics.mz_cmd_Nm;
  row.yaw_rate_ref_radps = ref.yaw_rate_radps;
  row.beta_ref_rad = ref.beta_rad;
  row.beta_bound_rad = ref.beta_bound_rad;
  row.chi = diagnostics.chi;
  row.rho = diagnostics.rho;
  row.mu = mu_nominal;
  row.x_m = x[kX];
  row.y_m = x[kY];
  row.psi_rad = x[kPsi];
  row.diagnostics = diagnostics;
  return row;
}

// Whether the state or its derivative at t is no longer finite, with the status and message in
// `result`.
bool Diverged(double t, const Stated& x, const Stated& derivative, SimulationResult* result) {
  const int bad = FirstNonFinite(x) >= 0 ? FirstNonFinite(x) : FirstNonFinite(derivative);
  if (bad < 0) return false;
  result->status = RunStatus::kDiverged;
  result->message = fmt::format("diverged at t = {:.4f} s: {} of {} is not finite", t,
                                FirstNonFinite(x) >= 0 ? "state" : "derivative", kStateNames[bad]);
  return true;
}

// Whether the run ends at t: spun or stopped, with the status and message in `result`. The spin
// guard first, and only while the car still moves: beta = atan2(vy, vx) is meaningless near
// standstill (any small velocity has some direction). A car sliding sideways has a small vx but
// a large total speed; it has not stopped, and once |beta| passes terminate_beta it has spun.
bool Ended(double t, double beta, double speed, double terminate_beta, double terminate_beta_deg,
           SimulationResult* result) {
  if (speed >= kStopSpeed_mps && std::abs(beta) > terminate_beta) {
    result->status = RunStatus::kSpun;
    result->message =
        fmt::format("spun at t = {:.4f} s: |beta| = {:.1f} deg > {:.1f} deg (speed {:.2f} m/s)", t,
                    std::abs(beta) * 180.0 / kPi, terminate_beta_deg, speed);
    return true;
  }
  if (speed < kStopSpeed_mps) {
    result->status = RunStatus::kStopped;
    result->message = fmt::format("stopped at t = {:.4f} s: speed = {:.3f} m/s < {:.1f} m/s", t,
                                  speed, kStopSpeed_mps);
    return true;
  }
  return false;
}

}  // namespace

const char* RunStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::kCompleted:
      return "completed";
    case RunStatus::kStopped:
      return "stopped";
    case RunStatus::kDiverged:
      return "diverged";
    case RunStatus::kSpun:
      return "spun";
  }
  return "?";
}

SimulationResult Simulate(const Scenario& scenario, Controller* controller,
                          const SimulationOptions& options) {
  NoController uncontrolled;
  if (controller == nullptr) controller = &uncontrolled;
  controller->Reset(scenario.vehicle);

  const VehicleParamsd plant = scenario.Plant();
  const DerivativeConstants<double> constants(plant);
  const double dt = scenario.dt_s;
  const long n_steps = std::lround(scenario.duration_s / dt);
  const long control_every = StepsPer(scenario.controller_dt_s, dt);
  const long log_every = StepsPer(scenario.log_dt_s, dt);
  const double control_dt = control_every * dt;
  const double spin_beta = scenario.spin_beta_deg * kPi / 180.0;
  const double terminate_beta = scenario.terminate_beta_deg * kPi / 180.0;

  SimulationResult result;
  result.scenario_name = scenario.name;
  result.controller_name = controller->Name();
  if (options.record_trace && options.trace_sink == nullptr) {
    result.trace.reserve(static_cast<size_t>(n_steps / log_every + 2));
  }

  ReferenceModel reference(scenario.vehicle, options.reference_time_constant_s);
  ActuatorModel actuators(options.actuator_limits);
  MetricsAccumulator metrics(scenario.score_from_s, spin_beta, scenario.initial_speed_mps);

  Stated x = InitialState(plant, scenario.initial_speed_mps);
  Stated k1{};
  Inputd u;
  // A drive torque turns the driven wheels only (VehicleParams::driven_axle).
  const auto set_drive = [&](double torque_Nm) {
    for (int i = 0; i < kNumWheels; ++i) {
      u.drive_torque_Nm[i] = IsDrivenWheel(plant.driven_axle, i) ? torque_Nm : 0.0;
    }
  };
  set_drive(scenario.drive_torque_Nm);
  VehicleOutputs<double> out;
  ControllerDiagnostics diagnostics;
  ActuatorCommand command;
  // The driver's steering is a known function of time: RK4 evaluates it at its stage times, so
  // the input adds no first-order error. AFS, brakes and friction are held over the step.
  double afs_applied = 0.0;
  const double ratio = plant.steering_ratio;
  // With a closed-loop driver its command is sampled at the step start and held.
  Driver* const driver = options.driver;
  if (driver != nullptr) driver->Reset(scenario);
  DriverCommand driver_command;
  const auto steer_at = [&](double t_s) {
    return driver != nullptr ? driver_command.steer_sw_deg : scenario.steering.SteerSwDeg(t_s);
  };
  // The steering actuator's transport delay (VehicleParams::steering_delay_s): the road-wheel
  // command at t is the driver's steer and the AFS angle of t - delay; a steering profile is read
  // at t - delay, a closed-loop driver's steer and the AFS angle from their histories. (Its lag is
  // a state of the model.) Without a delay the command is the current one.
  const double delay = plant.steering_delay_s;
  SteeringDelayLine afs_history(delay), driver_history(delay);
  const auto command_at = [&](double t_s, double afs_now) {
    if (!(delay > 0.0)) return steer_at(t_s) * kPi / 180.0 / ratio + afs_now;
    const double steer = driver != nullptr
                             ? driver_history.Delayed(t_s)
                             : scenario.steering.SteerSwDeg(std::max(t_s - delay, 0.0));
    return steer * kPi / 180.0 / ratio + afs_history.Delayed(t_s);
  };
  const auto rhs = [&](double t_stage, const Stated& s, Stated* d) {
    u.delta_rw_rad = command_at(t_stage, afs_applied);
    Derivative(s, u, plant, constants, d);
  };

  // Sensor noise: one seeded generator per run, drawn in a fixed order, so runs are reproducible.
  const SensorState sensors(scenario.sensors);
  std::mt19937_64 rng(scenario.sensors.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const bool position_dependent_friction = scenario.friction.kind == FrictionMap::Kind::kZones;
  long k = 0;
  for (;; ++k) {
    const double t = k * dt;
    if (driver != nullptr) {
      driver_command = driver->Command(t, x);
      set_drive(driver_command.drive_torque_Nm);
      if (delay > 0.0) driver_history.Push(t, driver_command.steer_sw_deg);
    }
    const double steer_sw_deg = steer_at(t);
    const double delta_driver = steer_sw_deg * kPi / 180.0 / ratio;
    if (position_dependent_friction) {
      const std::array<double, kNumWheels> wheel_x = WheelGroundX(x, plant);
      for (int i = 0; i < kNumWheels; ++i) u.mu[i] = scenario.friction.At(t, wheel_x[i], IsLeft(i));
    } else {
      for (int i = 0; i < kNumWheels; ++i) u.mu[i] = scenario.friction.At(t, x[kX], IsLeft(i));
    }
    const double mu_nominal = scenario.friction.Nominal(t, x[kX]);

    // Derivative at the step start, before the controller moves the actuators: it yields what the
    // sensors read now (accelerations, wheel forces for the truth record).
    if (delay > 0.0) afs_history.Push(t, actuators.applied().afs_rad);
    u.delta_rw_rad = delay > 0.0 ? command_at(t, 0.0) : delta_driver + actuators.applied().afs_rad;
    u.brake_torque_Nm = actuators.applied().brake_torque_Nm;
    Derivative(x, u, plant, constants, &k1, &out);

    const double vx = x[kVx], vy = x[kVy];
    const double beta = std::atan2(vy, vx);
    const double speed_sq = vx * vx + vy * vy;
    const double beta_dot = speed_sq > 0 ? (vx * k1[kVy] - vy * k1[kVx]) / speed_sq : 0.0;
    std::array<double, kNumWheels> slip{};
    for (int i = 0; i < kNumWheels; ++i) slip[i] = out.wheel[i].slip_ratio;

    if (k % control_every == 0) {
      Measurement meas = Sense(t, x, out, u, beta, beta_dot, sensors, &rng, &noise);
      meas.steer_sw_deg = steer_sw_deg;
      meas.delta_driver_rad = delta_driver;
      diagnostics = ControllerDiagnostics();
      command = controller->Step(meas, control_dt, &diagnostics);
      controller->Applied(actuators.Apply(command, control_dt));
      metrics.AddControllerSample(command, diagnostics, control_dt, slip);
      // If the actuators moved, the derivative for this step uses what they now apply.
      if (delay > 0.0) afs_history.Push(t, actuators.applied().afs_rad);
      const double new_delta =
          delay > 0.0 ? command_at(t, 0.0) : delta_driver + actuators.applied().afs_rad;
      if (new_delta != u.delta_rw_rad) {
        u.delta_rw_rad = new_delta;
        u.brake_torque_Nm = actuators.applied().brake_torque_Nm;
        // The same state: k1's rates of X, Y and psi stand.
        Derivative(x, u, plant, constants, &k1, &out, /*position_rates=*/false);
      } else if (actuators.applied().brake_torque_Nm != u.brake_torque_Nm) {
        u.brake_torque_Nm = actuators.applied().brake_torque_Nm;
        UpdateWheelSpinRates(x, u, plant, constants, out, &k1);  // the brakes alone moved
      }
    }

    const ReferenceOutput ref = reference.Step(delta_driver, vx, mu_nominal, dt);

    // Guards, before anything of this state is recorded.
    if (Diverged(t, x, k1, &result)) break;

    if (options.record_trace && k % log_every == 0) {
      const TraceRow row = Record(t, x, out, u, slip, beta, beta_dot, steer_sw_deg, delta_driver,
                                  actuators.applied().afs_rad, diagnostics, ref, mu_nominal);
      if (options.trace_sink != nullptr) {
        options.trace_sink->Add(row);
      } else {
        result.trace.push_back(row);
      }
    }

    MetricsSample sample{
        t,           dt,      beta, ref.beta_bound_rad,   x[kR], ref.yaw_rate_radps,
        out.ay_mps2, x[kPhi], vx,   &actuators.applied(), slip};
    if (k < n_steps) metrics.AddPlantStep(sample);

    if (Ended(t, beta, std::sqrt(speed_sq), terminate_beta, scenario.terminate_beta_deg, &result)) {
      break;
    }
    if (k >= n_steps) break;

    afs_applied = actuators.applied().afs_rad;
    Rk4StepFromK1(rhs, t, dt, k1, &x);
    for (int i = 0; i < kNumWheels; ++i) {
      if (x[kOmega + i] < 0.0) x[kOmega + i] = 0.0;  // a wheel does not spin backwards
    }
  }

  result.end_time_s = k * dt;
  result.final_state = x;
  result.metrics = metrics.Finish(x[kVx], result.end_time_s);
  return result;
}

}  // namespace yawlab
