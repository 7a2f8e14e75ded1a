// The comparison controller `mac`: our implementation of the textbook indirect adaptive scheme,
// standing in for the paper's MIMO adaptive baseline (Ahmadian et al., Vehicle System Dynamics
// 60(5), 2022), whose laws we do not have. It is not the authors' code.
//
// Each controller sample:
// 1. estimates the axle cornering stiffnesses [Cf, Cr] (N/rad per axle, starting at the nominal
//    2*C_alpha) from the bicycle model's regression y = Phi*theta on the measured motion, by a
//    normalised gradient with box projection to [min, max]_stiffness_factor x nominal; it adapts
//    only above min_adaptation_speed_mps, beyond the excitation dead zone min_excitation_rad and,
//    with freeze_on_saturation, when the actuators reached the previous command;
// 2. solves certainty-equivalence model following on the linear bicycle model x = [beta, r]
//    (K_m = diag(k_beta, k_r)) for u = [AFS road-wheel correction (rad), yaw moment (N*m)],
//    the reference from model/reference_model.h at the friction belief;
// 3. shares u between AFS and DYC by `allocation` (paper | weighted, the default, as MSMC's
//    bounded_beta | full) and turns the yaw moment into brake torques with the same
//    SlipController as MSMC.
// Below min_control_speed_mps, and with adapt_only, it commands nothing. The equations, the
// [decision]s (regressor filter, roll compensation, observer rebase, anti-windup) and the
// measured choice of the defaults: docs/controller.md, "The MAC baseline".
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
  // Estimator (step 1). Gamma in 1/(rad^2*s), kappa in 1/rad^2: at slip angles of 0.015 rad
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
  // Model following (step 2).
  double k_beta_per_s = 5.0;  // sideslip error decay rate
  double k_r_per_s = 20.0;    // yaw-rate error decay rate
  bool bounded_beta = true;
  double min_control_speed_mps = 3.0;
  double reference_time_constant_s = 0.05;
  // First-order filter on the measured yaw rate before the model following (0 = none), as in
  // MsmcConfig: k_r and the A_hat*x term pass gyro noise straight to the AFS.
  double yaw_rate_filter_time_constant_s = 0.0;
  // Coordination and allocation (step 3); the weighted allocation's terms as in MsmcConfig.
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

// The linear bicycle model of step 2 above at stiffnesses (cf, cr) and speed vx, with the rear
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

// One sample of the stiffness regression y = Phi*theta (step 1 above).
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
  void Reset(const VehicleParamsd& nominal) override;
  ActuatorCommand Step(const Measurement& m, double dt_s, ControllerDiagnostics* d) override;
  void Applied(const ActuatorCommand& applied) override;
  const MacConfig& config() const { return config_; }

  // Current estimates (N/rad, per axle) and how many samples adapted since Reset().
  double front_stiffness_N_per_rad() const { return estimator_->front_N_per_rad(); }
  double rear_stiffness_N_per_rad() const { return estimator_->rear_N_per_rad(); }
  long adapted_samples() const { return adapted_samples_; }

 private:
  double StepNominalRoll(double ay_mps2, double dt_s);
  void Adapt(const Measurement& m, double beta, double roll, double force_N, double mz_brake,
             double yaw_accel_radps2, double dt_s);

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
