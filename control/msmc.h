// The paper's controller: the MIMO sliding-mode upper layer (eqs. 25-49) with the phase-plane
// coordination of AFS and DYC (eqs. 50-51), on top of the wheel-slip lower layer (eqs. 52-62,
// slip_controller.h) and the sideslip observer (observer.h).
//
// Upper layer. Outputs y = [beta, r], inputs U = [U1 = Delta_y_c (front corrective lateral force,
// N), U2 = M_z (yaw moment, N*m)]:
//   [beta_dot; r_dot] = f(x) + G U,  G = [1/(m vx), 0; a/Izz, 1/Izz]          (30)
//   S = [beta - beta_d; r - r_d]                                                 (31)
//   U = G_hat^-1 (zeta_d - f_hat - K tanh(S/phi)),  G_hat^-1 = [m vx, 0; -a m vx, Izz]   (36, 49)
// [decision] (docs/controller.md, "Upper layer") the eq. 36 form with K inside G^-1, as the
// stability proof (eqs. 40-44) uses; K1 is in rad/s, K2 in rad/s^2. gain_placement "outside" gives
// eq. 49 as printed, U = G_hat^-1 (zeta_d - f_hat) - diag(m vx, Izz) K tanh(S/phi), with the same
// gain units. f_hat from eqs. 28-29 (nominal_model.h) with the driver's road-wheel angle, so U1 is
// the whole AFS correction: ddelta = U1 / (2*C_alpha_hat).
//
// Coordination (config `coordination`), chi and rho from the observer's beta, beta_dot:
//   paper         AFS gets (1 - rho)*U1, DYC rho*U2, exactly as the paper describes;
//   bounded_beta  [decision] the paper's stated goal taken literally: S1 = beta - clamp(beta,
//                 -beta_max, beta_max) (a dead zone: the sideslip channel acts only outside the
//                 bound, beta_max = atan(0.02 mu g)), and U from the weighted least-squares
//                 allocation min |W_s (G U - v)|^2 + |W_u(rho) U|^2 within the actuator limits,
//                 v = zeta_d - f_hat - K tanh(S/phi), W_s = diag(w_beta*m*vx, Izz) with w_beta = 0
//                 inside the bound, W_u = diag((rho + eps)/(2 C_alpha), (1 - rho + eps)/(T/2 *
//                 F_ref)) so AFS is cheap at rho = 0 and DYC cheap at rho = 1;
//   full          both inputs, always, no coordination (ablation).
// Ablations "AFS only" / "DYC only" fix rho at 0 / 1 and also remove the other actuator.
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

enum class CoordinationMode { kPaper, kBoundedBeta, kFull };
enum class GainPlacement { kInside, kOutside };
// How bounded_beta acts on a sideslip beyond its bound: through the paper's G row (a front
// lateral force U1, eq. 30's first row), or [decision] through the yaw-rate target (the
// kinematics beta_dot = ay/vx - r: lowering the tracked yaw rate by K1*tanh(S1/phi1) makes S1
// decay at the rate K1), so that the sideslip channel only ever asks for a moment out of the spin.
enum class SideslipChannel { kLateralForce, kYawRate };
const char* CoordinationModeName(CoordinationMode mode);
const char* GainPlacementName(GainPlacement placement);
const char* SideslipChannelName(SideslipChannel channel);

struct MsmcConfig {
  CoordinationMode mode = CoordinationMode::kBoundedBeta;
  GainPlacement gain_placement = GainPlacement::kInside;
  double k1_radps = 0.25;   // sideslip surface gain
  double k2_radps2 = 5.8;   // yaw-rate surface gain
  double phi1_rad = 0.005;  // boundary layers
  double phi2_radps = 0.03;
  CoordinationConfig coordination;
  // bounded_beta allocation
  double beta_weight = 1.0;               // w_beta outside the bound
  double allocation_epsilon = 1e-4;       // eps in W_u
  double dyc_reference_force_N = 3000.0;  // F_ref in W_u
  SideslipChannel sideslip_channel = SideslipChannel::kYawRate;
  // Brake engagement with hysteresis (0: always engaged, as in the paper): the brakes join the
  // allocation when |S2| exceeds brake_engage_radps or the sideslip leaves its bound, and leave it
  // when |S2| falls below brake_release_ratio * brake_engage_radps inside the bound. It ends the
  // self-sustained brake oscillation of a high-gain yaw loop around a small yaw-rate error.
  double brake_engage_radps = 0.0;
  double brake_release_ratio = 0.5;
  // bounded_beta: yaw-rate errors within the deadband are the car's own (0: none); the band is
  // oversteer_deadband_share (the car yaws more than its target) or understeer_deadband_share
  // (less) of the adhesion-limited yaw rate 0.85*mu*g/vx:
  // inside the band U = 0, the law fades in over the next band width (S2 measured from the band's
  // edge), and beyond the sideslip bound it always acts in full.
  double oversteer_deadband_share = 0.0;
  double understeer_deadband_share = 0.0;
  // [decision] A yaw-rate ceiling that keeps a sudden friction drop catchable (docs/controller.md,
  // "The friction-drop reserve"; reserve_friction 0, the default, leaves it off). On a road of
  // reserve_friction the tires hold at most r_low = reserve_friction*g/vx, so after a drop the
  // sideslip grows at about r - r_low while the brakes take the yaw rate back at some yaw
  // deceleration alpha (reserve_yaw_decel_radps2): from r0 and beta0 it peaks near
  // |beta0| + (r0 - r_low)^2 / (2 alpha). Keeping that below reserve_sideslip_rad caps the target
  // at r_low + sqrt(2 alpha (reserve_sideslip_rad - |beta|)) once the yaw rate has been above it
  // for a while (|r| through a first-order filter of reserve_time_constant_s, 0: at once), and
  // beyond that ceiling the yaw-rate deadbands do not apply.
  double reserve_friction = 0.0;
  double reserve_yaw_decel_radps2 = 0.15;
  double reserve_sideslip_rad = 0.26;
  double reserve_time_constant_s = 0.0;
  SlipControllerConfig slip;
  ObserverConfig observer;
  bool use_true_beta = false;  // ablation: the plant's beta instead of the observer's
  FrictionBeliefConfig friction;
  double reference_time_constant_s = 0.05;
  // The reference's K_US holds the nominal vehicle's roll steer (model/reference_model.h): the
  // car's own linear response is the target, not a neutral car's.
  bool reference_roll_steer = false;
  // The reference's dynamics: first-order lags of eqs. 20-21 (false, the paper's) or the linear
  // bicycle model's own states (true; model/reference_model.h).
  bool reference_bicycle_dynamics = false;
  // First-order filter on the measured yaw rate before the upper layer's surface S2 (0 = none):
  // the boundary layer turns K2/phi2 into a high-gain loop that amplifies gyro noise into AFS and
  // brake chattering.
  double yaw_rate_filter_time_constant_s = 0.0;
  // [decision] The AFS's reaching law on the switching curve of its rate limit (bounded_beta only;
  // docs/controller.md, "The AFS's rate limit"). 0, the default, leaves the law as it is. With
  // q > 0 the reaching term asked of the AFS, K2*tanh(S2/phi2) in rad/s^2, is capped at
  // sqrt(2*b*q*R*|S2|), b = a*2*C_alpha/Izz (the yaw acceleration per rad of AFS), R the AFS's
  // rate limit: from that curve the AFS, reversing at q*R, is back at its equivalent angle just as
  // S2 reaches zero, so the rate limit adds no lag for the yaw loop (or the driver) to overshoot
  // with. The equivalent control is not capped, and the brakes answer the uncapped law: their
  // moment is solved again with the AFS's share fixed.
  double afs_rate_share = 0.0;
  ActuatorLimits limits;  // for the allocation's bounds (the plant applies its own)
};

class MsmcController final : public Controller {
 public:
  explicit MsmcController(const MsmcConfig& config, std::string name = "msmc");
  std::string Name() const override { return name_; }
  void Reset(const VehicleParamsd& nominal) override;
  ActuatorCommand Step(const Measurement& m, double dt_s, ControllerDiagnostics* d) override;
  void Applied(const ActuatorCommand& applied) override { applied_ = applied; }
  const MsmcConfig& config() const { return config_; }

 private:
  MsmcConfig config_;
  std::string name_;
  VehicleParamsd p_;
  std::unique_ptr<ReferenceModel> reference_;
  std::unique_ptr<SideslipObserver> observer_;
  std::unique_ptr<SlipController> slip_;
  std::unique_ptr<FrictionBelief> friction_;
  ActuatorCommand applied_;
  bool brakes_engaged_ = false;
  double yaw_rate_filtered_ = 0.0;
  FirstOrderBlend yaw_rate_blend_;   // tau = 0 passes the measurement through
  double sustained_yaw_rate_ = 0.0;  // |r| filtered for the friction-drop reserve
  FirstOrderBlend sustained_blend_;
};

// The bounded-beta allocation on its own (for tests): minimises |A U - c|^2 with
// A = [W_s G; W_u], c = [W_s v; 0], subject to |U1| <= u1_max, |U2| <= u2_max (exact for two
// variables: the best of the unconstrained point and the box's edges and corners).
struct AllocationProblem {
  double ws1, ws2;       // W_s diagonal
  double g11, g21, g22;  // G (g12 = 0)
  double v1, v2;
  double wu1, wu2;  // W_u diagonal
  double u1_max, u2_max;
};
void SolveAllocation(const AllocationProblem& problem, double* u1, double* u2);

}  // namespace yawlab
