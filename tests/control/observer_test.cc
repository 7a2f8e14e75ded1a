// The sideslip observer (control/observer.h) against the plant's beta on the paper's scenarios,
// closed loop with the shipped default, with and without sensor noise and an ay bias. The error
// is measured while |beta| < 15 deg (the spun part of a run is outside what anyone estimates).
#include "control/observer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "control/io/controller_io.h"
#include "sim/io/scenario_io.h"
#include "sim/simulator.h"

namespace yawlab {
namespace {

struct EstimationError {
  double rms = 0, max = 0;
};

EstimationError ObserverError(const std::string& scenario, const SensorModel& sensors) {
  Scenario s = LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/" + scenario + ".json");
  s.sensors = sensors;
  const ControllerSpec spec =
      LoadControllerSpec(std::string(YAWLAB_DATA_DIR) + "/controllers/msmc_paper_tuned.json");
  SimulationOptions o;
  o.actuator_limits = spec.limits;
  const auto controller = MakeController(spec);
  const SimulationResult r = Simulate(s, controller.get(), o);
  EstimationError e;
  int n = 0;
  for (const TraceRow& row : r.trace) {
    if (std::abs(row.beta_rad) > 15.0 * 3.14159265358979 / 180.0) break;
    const double err = row.diagnostics.beta_est_rad - row.beta_rad;
    e.rms += err * err;
    e.max = std::max(e.max, std::abs(err));
    ++n;
  }
  e.rms = std::sqrt(e.rms / n);
  return e;
}

SensorModel Noisy() {
  SensorModel m;
  m.yaw_rate_noise_radps = 0.004;
  m.ay_noise_mps2 = 0.05;
  m.ax_noise_mps2 = 0.05;
  return m;
}

// Measured (README): 0.0023 / 0.0029 rad on jturn_slippery, 0.0019 / 0.0043 rad on dlc_gravel.
TEST(Observer, TracksTheSideslipOnThePaperScenarios) {
  for (const char* name : {"jturn_slippery", "dlc_gravel", "jturn_ice_entry"}) {
    const EstimationError e = ObserverError(name, SensorModel());
    EXPECT_LT(e.rms, 0.005) << name;
    EXPECT_LT(e.max, 0.01) << name;
  }
}

TEST(Observer, SensorNoiseBarelyChangesTheEstimate) {
  for (const char* name : {"jturn_slippery", "dlc_gravel"}) {
    const EstimationError e = ObserverError(name, Noisy());
    EXPECT_LT(e.rms, 0.005) << name;
    EXPECT_LT(e.max, 0.01) << name;
  }
}

// An ay bias integrates in the kinematic path (0.1 m/s^2 / 22 m/s = 0.0045 rad/s) and the model
// correction is weak near the limit: the error grows to a few hundredths of a radian.
TEST(Observer, AnAyBiasCostsAFewHundredthsOfARadian) {
  SensorModel biased = Noisy();
  biased.ay_bias_mps2 = 0.1;
  const EstimationError j = ObserverError("jturn_slippery", biased);
  EXPECT_LT(j.max, 0.06);
  EXPECT_GT(j.max, 0.01);  // the bias does show: this is not a test that cannot fail
  const EstimationError d = ObserverError("dlc_gravel", biased);
  EXPECT_LT(d.max, 0.03);
}

TEST(Observer, StraightRunningEstimatesZeroAndBrakesGiveTheirYawMoment) {
  const VehicleParamsd p;
  SideslipObserver obs(p, ObserverConfig());
  Measurement m;
  m.vx_mps = 20.0;
  for (double& w : m.omega_radps) w = 20.0 / p.wheel_radius_m;
  ObserverOutput out;
  for (int k = 0; k < 1000; ++k) out = obs.Update(m, 0.0, 0.9, 1e-3);
  EXPECT_NEAR(out.beta_rad, 0.0, 1e-12);
  ActuatorCommand right_rear;
  right_rear.brake_torque_Nm[kRr] = 300.0;
  EXPECT_NEAR(YawMomentOfBrakes(p, right_rear), 0.5 * p.track_width_m * 300.0 / p.wheel_radius_m,
              1e-9);
}

}  // namespace
}  // namespace yawlab
