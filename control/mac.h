// The comparison controller `mac`: our implementation of the standard indirect adaptive scheme.
// The paper compares MSMC with the MIMO adaptive controller of Ahmadian et al. (Vehicle System
// Dynamics 60(5), 2022), whose laws are not in our sources (CONTROL.md, "Baselines"). This is not
// the authors' code: it is the textbook indirect scheme (online parameter estimation, then
// certainty-equivalence model following) on the same observer, reference, coordination and lower
// layer as MSMC.
//
// 1. Estimation of the axle cornering stiffnesses theta = [Cf, Cr] (N/rad per axle, nominal
//    2*C_alpha each) from the bicycle model's regression on the measured motion
//      y = Phi*theta,  y = [m*ay; Izz*r_dot - Mz_brake],  Phi = [alpha_f, alpha_r; a*alpha_f,
//      -b*alpha_r],  alpha_f = delta_f - beta_hat - a*r/vx,  alpha_r = -beta_hat + b*r/vx,
//    delta_f = driver's road-wheel angle + applied AFS, r_dot = the observer's filtered yaw
//    acceleration, Mz_brake = YawMomentOfBrakes(applied), nominal m, Izz, a, b. Normalised
//    gradient with projection (chosen over RLS: no covariance to wind up or to reset after the
//    tires saturate, one gain per axle to tune):
//      theta_dot = Gamma*Phi^T*(y - Phi*theta) / (1 + kappa*|Phi|^2),  Gamma = diag(g_f, g_r),
//    explicit Euler per sample, then theta clamped to [min, max]_stiffness_factor x nominal (the
//    box projection, exact for a diagonal Gamma). |Phi| is the Frobenius norm; with a, b near
//    1.2 m the force row (N) and the moment row (N*m) weigh about equally. The rate is
//    Gamma*|Phi|^2 for small excitation and tends to Gamma/kappa (10 1/s) for large, so the
//    estimator stays slower than the model following (k_r = 20 1/s): the time-scale separation
//    that certainty equivalence needs.
//    [decision] Regressor filter: the observer's r_dot is a first-order-filtered difference
//    (observer.yaw_accel_time_constant_s); the other regressor signals pass the same filter, so
//    y_f = Phi_f*theta holds for constant theta without a phase error between the rows.
//    [decision] Roll (roll_compensation): the nominal roll dynamics of eqs. 2 and 4, driven by the
//    measured ay (Ixx*p_dot = -ms*hs*ay + ms*g*hs*sin(phi) - K_theta*phi - C_theta*p), give the
//    roll steer K_rsf*phi, K_rsr*phi (eqs. 10-11) added to alpha_f, alpha_r, and the term
//    ms*hs*p_dot that m*ay leaves out of Fyf + Fyr (eq. 2). Without it, on Table 1's car the roll
//    steer alone biases Cf up and Cr down by about 10 % at ay = 2 m/s^2, more near the roll
//    resonance (1.2 Hz). The same roll steer enters the control model below.
//    [decision] Observer rebase (observer_correction): the observer's model-based estimate inverts
//    the *nominal* rear tire without roll steer, so at low frequency beta_hat, and with it the rear
//    estimate, is pulled back to nominal (circular identification). The MAC adds a correction c
//    with c_dot = w*(beta_model_mac - beta_model_obs - c)/tau_blend, beta_model_mac = K_rsr*phi +
//    b*r/vx - alpha_r(Fyr; Cr_hat) (eq. 28 inverted at the estimated stiffness), w and tau_blend
//    the observer's: for the observer's linear blend this is the same observer run with Cr_hat.
//    The low-frequency content then carries no information on Cr either way; the transients
//    (above 1/tau_blend, where beta_hat follows the kinematics) identify it.
//    [decision] Adaptation runs only when (a) vx > min_adaptation_speed_mps (slip angles divide by
//    vx), (b) |(alpha_f, alpha_r)| of the filtered regressor exceeds min_excitation_rad (a dead
//    zone: near zero slip the residual is dominated by the errors of beta_hat and of the tire
//    lag, not by the stiffness), (c) with freeze_on_saturation, the actuators reached the previous
//    command (anti-windup, section 4).
//    Identifiability: the rows use the nominal m and Izz, so the estimates are stiffnesses in
//    nominal-mass units (C/m and C/Izz are what the regression sees; a heavier plant gives lower
//    estimates), which is what the certainty-equivalence model uses. At the friction limit they
//    become the secant stiffness F/alpha (down to the lower bound), which keeps the model's force
//    right at the current slip angle but its slope wrong.
//
// 2. Certainty-equivalence model following on the bicycle model x = [beta, r],
//    u = [ddelta (AFS road-wheel correction, rad), Mz (N*m)], delta = driver's road-wheel angle:
//      x_dot = A_hat*x + E_hat*delta_f + E_r*delta_r + B_hat*u,
//      A_hat = [-(Cf+Cr)/(m vx), (b Cr - a Cf)/(m vx^2) - 1; (b Cr - a Cf)/Izz,
//               -(a^2 Cf + b^2 Cr)/(Izz vx)],
//      E_hat = [Cf/(m vx); a Cf/Izz],  B_hat = [Cf/(m vx), 0; a Cf/Izz, 1/Izz],
//      E_r = [Cr/(m vx); -b Cr/Izz],  delta_f = delta + K_rsf*phi,  delta_r = K_rsr*phi
//    (delta_f = delta, delta_r = 0 without roll_compensation). The input solves
//      B_hat*u = v,  v = x_m_dot - A_hat*x - E_hat*delta_f - E_r*delta_r - K_m*(x - x_m),
//    K_m = diag(k_beta, k_r), so with a perfect model the error obeys e_dot = -K_m*e. Exactly:
//      ddelta = m*vx*v1/Cf,  Mz = Izz*v2 - a*Cf*ddelta.
//    x_m = [beta_d, r_d] and x_m_dot from model/reference_model.h (ReferenceModel::Step at the
//    driver's angle with the friction belief; filters reference_time_constant_s = 0.05 s).
//    Gains: k_beta = 5 1/s, about the open-loop sideslip pole (Cf+Cr)/(m vx) = 5.7 1/s at 22 m/s;
//    k_r = 20 1/s = 1/reference_time_constant_s, five times the open-loop yaw pole (a^2 Cf +
//    b^2 Cr)/(Izz vx) = 4.3 1/s, and still slow against the tire lag (RL_y/vx = 14 ms) and the
//    1 ms sample. Measured on jturn_slippery (weighted allocation, observer): k_r = 10, 20, 40
//    give yaw-rate RMS errors of 0.0051, 0.0036, 0.0029 rad/s, with AFS chattering rising
//    (0.018, 0.020, 0.025 rad/s); k_beta hardly matters there (beta stays within its bound).
//    bounded_beta (default) [decision], as for the default MSMC: the sideslip is tracked only
//    outside its bound: x_m[0] = clamp(beta_hat, -beta_bound, beta_bound), beta_bound from the
//    reference. Outside the bound x_m_dot[0] = 0 (the clamp's derivative; the bound is held), so
//    the row asks the sideslip to return to the bound at rate k_beta. Inside, x_m_dot[0] is the
//    model's own sideslip rate, so v1 = 0: the row asks nothing (with the exact solve, no AFS;
//    with the weighted allocation the row's weight is 0 there anyway). The clamp's literal
//    derivative inside (beta_hat_dot) would make the exact solve an integrator of the model
//    residual with gain 1/B_hat[0][0] per sample. Without bounded_beta, x_m[0] = beta_d.
//    Below min_control_speed_mps, and with adapt_only, the controller commands nothing.
//
// 3. Coordination (coordination.h): chi (eq. 50) and rho (eq. 51, continuous ramp) from the
//    beta and beta_dot the MAC uses. `allocation`:
//      paper     AFS gets (1 - rho)*ddelta, DYC rho*Mz of the exact solution (the paper's split);
//      weighted  (default) the allocation of MSMC's bounded_beta mode, SolveAllocation in msmc.h:
//                min |W_s (B_hat u - v)|^2 + |W_u u|^2 within the AFS range and the yaw moment of
//                one fully braked side, W_s = diag(w_beta*m*vx, Izz) with w_beta = 0 inside the
//                bound, W_u = diag(rho + eps, (1 - rho + eps)/(T/2 * F_ref)) (rad^-1, (N*m)^-1):
//                AFS cheap at rho = 0, DYC cheap at rho = 1;
//      full      the exact solution, both inputs always (ablation).
//    Measured on jturn_slippery with the observer: weighted peak |beta| 0.076 rad, yaw-rate RMS
//    error 0.0036 rad/s; paper 0.24 rad and 0.070 rad/s (inside the bound at rho = 0 it does
//    nothing, and one braked rear wheel at the slip cap cannot give the moment it asks for);
//    full 0.22 rad and 0.041 rad/s. Hence the default, which CONTROL.md's "same coordination" as
//    MSMC also asks for.
//    The yaw moment goes through the same SlipController as MSMC (slip_controller.h); the AFS
//    angle is ActuatorCommand::afs_rad (the actuator model applies the range and rate limits).
//
// 4. Anti-windup [decision]. The control law is static (no integrator), so only the estimator can
//    wind up. The simulator reports what was applied (Applied()); the regression always uses the
//    applied AFS and brakes, and with freeze_on_saturation (default) the estimator does not adapt
//    on the sample after one where the AFS or any brake did not reach its command (range or rate
//    limit): there the quasi-static YawMomentOfBrakes is furthest from the true brake moment, and
//    the residual is not the stiffness's to explain.
#pragma once

#include <memory>
#include <string>

#include "control/actuators.h"
#include "control/controller.h"
#include "control/coordination.h"
#include "control/friction_estimator.h"
#include "control/observer.h"
#include "control/slip_controller.h"
#include "model/first_order_filter.h"
#include "model/reference_model.h"
#include "model/vehicle_params.h"

namespace yawlab {

enum class MacAllocation { kPaper, kWeighted, kFull };
const char* MacAllocationName(MacAllocation allocation);

struct MacConfig {
  // Estimator (section 1). Gamma in 1/(rad^2*s), kappa in 1/rad^2: at slip angles of 0.015 rad
  // (|Phi|^2 ~ 1e-3) the rate is ~2 1/s; for large excitation it tends to gamma/kappa = 10 1/s.
  double gamma_front_per_rad2_s = 1.0e4;
  double gamma_rear_per_rad2_s = 1.0e4;
  double normalisation_per_rad2 = 1.0e3;  // kappa
  double min_stiffness_factor = 0.2;      // projection bounds, x nominal 2*C_alpha
  double max_stiffness_factor = 1.5;
  double min_excitation_rad = 0.005;  // dead zone on |(alpha_f, alpha_r)|
  double min_adaptation_speed_mps = 3.0;
  bool regressor_filter = true;
  bool roll_compensation = true;    // nominal roll model: roll steer and ms*hs*p_dot
  bool observer_correction = true;  // rebase beta_hat on the estimated rear stiffness
  bool freeze_on_saturation = true;
  bool adaptation = true;   // false: the nominal stiffnesses throughout (ablation)
  bool adapt_only = false;  // estimate, but command nothing (estimator tests, open-loop runs)
  // Model following (section 2).
  double k_beta_per_s = 5.0;  // sideslip error decay rate
  double k_r_per_s = 20.0;    // yaw-rate error decay rate
  bool bounded_beta = true;
  double min_control_speed_mps = 3.0;
  double reference_time_constant_s = 0.05;
  // First-order filter on the measured yaw rate before the model following (0 = none), as in
  // MsmcConfig: k_r and the A_hat*x term pass gyro noise straight to the AFS.
  double yaw_rate_filter_time_constant_s = 0.0;
  // Coordination and allocation (section 3); the weighted allocation's terms as in MsmcConfig.
  MacAllocation allocation = MacAllocation::kWeighted;
  double beta_weight = 1.0;               // w_beta outside the bound
  double allocation_epsilon = 1e-4;       // eps in W_u
  double dyc_reference_force_N = 3000.0;  // F_ref in W_u
  ActuatorLimits limits;                  // the allocation's bounds (the plant applies its own)
  CoordinationConfig coordination;
  SlipControllerConfig slip;
  ObserverConfig observer;
  bool use_true_beta = false;  // ablation: truth.beta_rad, truth.beta_dot_radps
  FrictionBeliefConfig friction;
};

// The linear bicycle model of section 2 above at stiffnesses (cf, cr) and speed vx, with the rear
// steer column E_r = [Cr/(m vx); -b*Cr/Izz] for the roll steer of the rear axle.
struct LinearBicycleModel {
  double a11, a12, a21, a22;  // A_hat
  double e1, e2;              // E_hat (front road-wheel angle)
  double er1, er2;            // E_r (rear roll-steer angle)
  double b11, b21, b22;       // B_hat (b12 = 0)
};
LinearBicycleModel MakeLinearBicycleModel(const VehicleParamsd& p, double cf_N_per_rad,
                                          double cr_N_per_rad, double vx_mps);

// What model following asks for: x = [beta, r], x_m, x_m_dot and the steer angles.
struct ModelFollowingTarget {
  double beta_rad = 0, r_radps = 0;
  double beta_m_rad = 0, r_m_radps = 0;
  double beta_m_dot_radps = 0, r_m_dot_radps2 = 0;
  double delta_front_rad = 0;  // driver's road-wheel angle (+ front roll steer)
  double delta_rear_rad = 0;   // rear roll steer
};
// v = x_m_dot - A*x - E*delta_front - E_r*delta_rear - K_m*(x - x_m): what B_hat*u must equal.
struct ModelFollowingDemand {
  double v1_radps;
  double v2_radps2;
};
ModelFollowingDemand MakeModelFollowingDemand(const LinearBicycleModel& model,
                                              const ModelFollowingTarget& target,
                                              double k_beta_per_s, double k_r_per_s);
// The exact solution of B_hat*u = v (B_hat is lower triangular and invertible for Cf > 0):
// ddelta = v1/b11, Mz = (v2 - b21*ddelta)/b22.
struct ModelFollowingInput {
  double ddelta_rad;
  double mz_Nm;
};
ModelFollowingInput SolveModelFollowing(const LinearBicycleModel& model,
                                        const ModelFollowingDemand& demand);

// One sample of the stiffness regression y = Phi*theta (section 1 above).
struct StiffnessRegression {
  double force_N;    // y[0] = m*ay (+ ms*hs*p_dot with roll_compensation) = Fyf + Fyr
  double moment_Nm;  // y[1] = Izz*r_dot - Mz_brake = a*Fyf - b*Fyr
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
  // `nominal` is the controller's model (a scenario's vehicle); the estimates restart at 2*C_alpha.
  using Controller::Reset;
  void Reset(const VehicleParamsd& nominal) override;
  ActuatorCommand Step(const Measurement& m, double dt_s, ControllerDiagnostics* d) override;
  void Applied(const ActuatorCommand& applied) override;
  const MacConfig& config() const { return config_; }

  // Current estimates (N/rad, per axle) and how many samples adapted since Reset().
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
  std::unique_ptr<FrictionBelief> friction_;
  ActuatorCommand commanded_;  // the last command (to detect saturation in Applied())
  ActuatorCommand applied_;    // what the actuators applied over the last sample
  bool saturated_ = false;     // the last sample's command was not reached
  bool filter_started_ = false;
  StiffnessRegression filtered_{};  // regressor filter state
  double roll_rad_ = 0.0;           // nominal roll model state (roll_compensation)
  double roll_rate_radps_ = 0.0;
  double beta_correction_rad_ = 0.0;  // observer_correction state
  double yaw_rate_filtered_ = 0.0;    // yaw_rate_filter_time_constant_s state
  FirstOrderBlend regressor_blend_;
  FirstOrderBlend yaw_rate_blend_;
  long adapted_samples_ = 0;
};

}  // namespace yawlab
