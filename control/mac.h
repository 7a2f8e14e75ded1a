// The comparison controller `mac`: our implementation of the standard indirect adaptive scheme.
// The paper compares MSMC with the MIMO adaptive controller of Ahmadian et al. (Vehicle System
// Dynamics 60(5), 2022), whose laws are not in our sources (CONTROL.md, "Baselines"). This is NOT
// the authors' code: it is the textbook indirect scheme (online parameter estimation, then
// certainty-equivalence model following) on the same observer, coordination and lower layer as
// MSMC.
//
// 1. Estimation of the axle cornering stiffnesses theta = [Cf, Cr] (N/rad, per axle; nominal
//    2*C_alpha each) from the linear regression of the bicycle model on the measured motion
//      y = Phi*theta,  y = [m*ay; Izz*r_dot - Mz_brake],
//      Phi = [alpha_f, alpha_r; a*alpha_f, -b*alpha_r],
//      alpha_f = delta_f - beta_hat - a*r/vx,  alpha_r = -beta_hat + b*r/vx,
//    with delta_f = driver's road-wheel angle + applied AFS, beta_hat the observer's (observer.h),
//    r_dot the observer's filtered yaw acceleration, Mz_brake = YawMomentOfBrakes(applied) and the
//    nominal m, Izz, a, b. Normalised gradient with projection:
//      theta_dot = Gamma*Phi^T*(y - Phi*theta) / (1 + kappa*|Phi|^2),  Gamma = diag(g_f, g_r),
//      theta clamped to [min_stiffness_factor, max_stiffness_factor] x nominal (the box
//      projection, exact for a diagonal Gamma), integrated by explicit Euler per sample.
//    |Phi| is the Frobenius norm. With the nominal a, b near 1.2 m, the force row (N) and the
//    moment row (N*m) weigh about equally. For large excitation the rate tends to Gamma/kappa
//    (bounded whatever the amplitude); for small excitation it is Gamma*|Phi|^2. [decision]
//    Regressor filter: the observer's r_dot is a first-order-filtered difference (time constant
//    observer.yaw_accel_time_constant_s); m*ay, Mz_brake, alpha_f and alpha_r pass the same filter,
//    so y_f = Phi_f*theta holds exactly for constant theta (no phase mismatch between the rows).
//    Option regressor_filter. [decision] Adaptation runs only when (a) vx >
//    min_adaptation_speed_mps (the slip angles divide by vx), (b) the excitation |(alpha_f,
//    alpha_r)| of the filtered regressor exceeds min_excitation_rad (a dead zone: near zero slip
//    the regression is dominated by the errors of beta_hat, roll steer and tire lag, not by the
//    stiffness), and (c) when freeze_on_saturation, the actuators applied what was commanded on the
//    previous sample (see anti-windup below). Identifiability: the rows use the nominal m, Izz, so
//    what is identified is the stiffness *in nominal-mass units* (C/m and C/Izz are what the
//    regression sees); with a plant heavier than nominal the estimates come out lower by that
//    ratio, which is what the certainty- equivalence model needs. At low frequencies the observer's
//    beta_hat is itself built from the nominal rear tire (observer.h), so the rear estimate is
//    pulled toward nominal there; the information about the true stiffness comes from transients
//    (above 1/blend_time_constant_s), where beta_hat follows the kinematics.
//
// 2. Certainty-equivalence model following on the bicycle model x = [beta, r],
//    u = [ddelta (AFS road-wheel correction, rad), Mz (N*m)], delta = driver's road-wheel angle:
//      x_dot = A_hat*x + E_hat*delta + B_hat*u,
//      A_hat = [-(Cf+Cr)/(m vx), (b Cr - a Cf)/(m vx^2) - 1; (b Cr - a Cf)/Izz,
//               -(a^2 Cf + b^2 Cr)/(Izz vx)],
//      E_hat = [Cf/(m vx); a Cf/Izz],  B_hat = [Cf/(m vx), 0; a Cf/Izz, 1/Izz],
//    and the input solves  B_hat*u = x_m_dot - A_hat*x - E_hat*delta - K_m*(x - x_m),
//    K_m = diag(k_beta, k_r), so with a perfect model the error obeys e_dot = -K_m*e:
//      ddelta = m*vx*v1/Cf,  Mz = Izz*v2 - a*Cf*ddelta.
//    x_m = [beta_d, r_d] with analytic derivatives from model/reference_model.h
//    (ReferenceModel::Step at the driver's angle with the controller's friction belief).
//    bounded_beta (default) [decision], as for the default MSMC: the sideslip is tracked only
//    outside its bound, x_m[0] = clamp(beta_hat, -beta_bound, beta_bound), and x_m_dot[0] is the
//    model's own sideslip rate A_hat[0]*x + E_hat[0]*delta, so the sideslip row reduces to
//    B_hat[0]*u = -k_beta*(beta_hat - clamp(beta_hat)): it asks nothing inside the bound and
//    pushes beta back at rate k_beta outside, continuously across the bound. (The clamp's literal
//    derivative, beta_hat_dot inside the bound, would turn the row into an integrator of the model
//    residual with gain 1/B_hat[0][0] per sample.) Without bounded_beta, x_m[0] = beta_d.
//    Below min_control_speed_mps the controller commands nothing.
//
// 3. Coordination (coordination.h) on the observer's beta and beta_dot, chi (eq. 50) and rho
//    (eq. 51 as a continuous ramp). allocation:
//      paper  AFS gets (1 - rho)*ddelta, DYC rho*Mz (the paper's split, as MSMC's `paper`);
//      full   both, always (ablation).
//    The yaw moment goes through the same SlipController as MSMC (slip_controller.h); the AFS angle
//    is ActuatorCommand::afs_rad (the actuator model applies the range and rate limits).
//
// 4. Anti-windup [decision]. The control law is static (no integrator), so only the estimator can
//    wind up. The simulator reports what was applied (Applied()); the regression always uses the
//    applied AFS and brakes, and with freeze_on_saturation (default) the estimator does not adapt
//    on the sample that follows one where the AFS or any brake did not reach its command (range or
//    rate limit): there the brake moment of the quasi-static YawMomentOfBrakes is furthest from
//    the true one and the tracking error is not the estimator's to explain.
#pragma once

#include <memory>
#include <string>

#include "control/controller.h"
#include "control/coordination.h"
#include "control/observer.h"
#include "control/slip_controller.h"
#include "model/reference_model.h"
#include "model/vehicle_params.h"

namespace yawlab {

enum class MacAllocation { kPaper, kFull };
const char* MacAllocationName(MacAllocation allocation);

struct MacConfig {
  // Estimator (normalised gradient). Gamma in 1/(rad^2*s), kappa in 1/rad^2: with |Phi| ~ 0.03
  // (slip angles of ~0.015 rad) the rate is ~2 1/s; for large excitation it tends to
  // gamma/kappa = 10 1/s.
  double gamma_front_per_rad2_s = 1.0e4;
  double gamma_rear_per_rad2_s = 1.0e4;
  double normalisation_per_rad2 = 1.0e3;  // kappa
  double min_stiffness_factor = 0.2;      // projection bounds, x nominal 2*C_alpha
  double max_stiffness_factor = 1.5;
  double min_excitation_rad = 0.005;  // dead zone on |(alpha_f, alpha_r)|
  double min_adaptation_speed_mps = 3.0;
  bool regressor_filter = true;
  bool freeze_on_saturation = true;
  bool adaptation = true;  // false: the nominal stiffnesses throughout (ablation)
  // Model following.
  double k_beta_per_s = 5.0;  // sideslip error decay rate
  double k_r_per_s = 10.0;    // yaw-rate error decay rate
  bool bounded_beta = true;
  double min_control_speed_mps = 3.0;
  MacAllocation allocation = MacAllocation::kPaper;
  CoordinationConfig coordination;
  SlipControllerConfig slip;
  ObserverConfig observer;
  bool use_true_beta = false;     // ablation: truth.beta_rad, truth.beta_dot_radps
  double friction_belief = -1.0;  // < 0: the true mu under the front-left wheel, else this value
  double reference_time_constant_s = 0.05;
  bool adapt_only = false;  // estimate, but command nothing (estimator tests, open-loop runs)
};

// The linear bicycle model of section 2 above at stiffnesses (cf, cr) and speed vx.
struct LinearBicycleModel {
  double a11, a12, a21, a22;  // A_hat
  double e1, e2;              // E_hat
  double b11, b21, b22;       // B_hat (b12 = 0)
};
LinearBicycleModel MakeLinearBicycleModel(const VehicleParamsd& p, double cf_N_per_rad,
                                          double cr_N_per_rad, double vx_mps);

// The certainty-equivalence input: solves B*u = x_m_dot - A*x - E*delta - K*(x - x_m).
struct ModelFollowingInput {
  double ddelta_rad;
  double mz_Nm;
};
ModelFollowingInput SolveModelFollowing(const LinearBicycleModel& model, double beta_rad,
                                        double r_radps, double beta_m_rad, double r_m_radps,
                                        double beta_m_dot_radps, double r_m_dot_radps2,
                                        double delta_rad, double k_beta_per_s, double k_r_per_s);

// One sample of the stiffness regression y = Phi*theta (section 1 above).
struct StiffnessRegression {
  double force_N;    // y[0] = m*ay
  double moment_Nm;  // y[1] = Izz*r_dot - Mz_brake
  double alpha_front_rad;
  double alpha_rear_rad;
};

// The normalised-gradient estimator with projection, on its own (for tests and reuse).
class AxleStiffnessEstimator {
 public:
  AxleStiffnessEstimator(const VehicleParamsd& nominal, const MacConfig& config);
  void Reset();
  // One gradient step of length dt_s on the sample (no dead zone here: the caller decides).
  void Update(const StiffnessRegression& sample, double dt_s);
  double front_N_per_rad() const { return cf_; }
  double rear_N_per_rad() const { return cr_; }
  double nominal_N_per_rad() const { return nominal_; }
  double min_N_per_rad() const { return lo_; }
  double max_N_per_rad() const { return hi_; }

 private:
  double a_m_, b_m_;
  double gamma_f_, gamma_r_, kappa_;
  double nominal_, lo_, hi_;
  double cf_, cr_;
};

class MacController final : public Controller {
 public:
  explicit MacController(const MacConfig& config = {}, std::string name = "mac");
  std::string Name() const override { return name_; }
  // The nominal vehicle is scenario.vehicle; the estimates restart at 2*C_alpha.
  void Reset(const Scenario& scenario) override;
  ActuatorCommand Step(const Measurement& m, double dt_s, ControllerDiagnostics* d) override;
  void Applied(const ActuatorCommand& applied) override;
  const MacConfig& config() const { return config_; }

  // Current estimates (N/rad, per axle) and how many samples adapted so far.
  double front_stiffness_N_per_rad() const { return estimator_->front_N_per_rad(); }
  double rear_stiffness_N_per_rad() const { return estimator_->rear_N_per_rad(); }
  long adapted_samples() const { return adapted_samples_; }

 private:
  MacConfig config_;
  std::string name_;
  VehicleParamsd p_;
  std::unique_ptr<ReferenceModel> reference_;
  std::unique_ptr<SideslipObserver> observer_;
  std::unique_ptr<SlipController> slip_;
  std::unique_ptr<AxleStiffnessEstimator> estimator_;
  ActuatorCommand commanded_;  // the last command (to detect saturation in Applied())
  ActuatorCommand applied_;    // what the actuators applied over the last sample
  bool saturated_ = false;     // the last sample's command was not reached
  bool filter_started_ = false;
  StiffnessRegression filtered_{};  // regressor filter state
  long adapted_samples_ = 0;
};

}  // namespace yawlab
