#include "control/msmc.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "control/nominal_model.h"

namespace yawlab {

const char* CoordinationModeName(CoordinationMode mode) {
  switch (mode) {
    case CoordinationMode::kPaper:
      return "paper";
    case CoordinationMode::kBoundedBeta:
      return "bounded_beta";
    case CoordinationMode::kFull:
      return "full";
  }
  return "?";
}

const char* GainPlacementName(GainPlacement placement) {
  return placement == GainPlacement::kInside ? "inside" : "outside";
}

const char* SideslipChannelName(SideslipChannel channel) {
  return channel == SideslipChannel::kYawRate ? "yaw_rate" : "lateral_force";
}

void SolveAllocation(const AllocationProblem& q, double* u1, double* u2) {
  // Normal equations of the stacked problem.
  const double a11 = q.ws1 * q.g11, a21 = q.ws2 * q.g21, a22 = q.ws2 * q.g22;
  const double c1 = q.ws1 * q.v1, c2 = q.ws2 * q.v2;
  const double h11 = a11 * a11 + a21 * a21 + q.wu1 * q.wu1;
  const double h12 = a21 * a22;
  const double h22 = a22 * a22 + q.wu2 * q.wu2;
  const double b1 = a11 * c1 + a21 * c2, b2 = a22 * c2;
  const auto cost = [&](double x1, double x2) {
    const double e1 = a11 * x1 - c1, e2 = a21 * x1 + a22 * x2 - c2;
    return e1 * e1 + e2 * e2 + q.wu1 * q.wu1 * x1 * x1 + q.wu2 * q.wu2 * x2 * x2;
  };
  const auto clamp1 = [&](double x) { return std::clamp(x, -q.u1_max, q.u1_max); };
  const auto clamp2 = [&](double x) { return std::clamp(x, -q.u2_max, q.u2_max); };
  const double det = h11 * h22 - h12 * h12;
  double best1 = 0, best2 = 0, best = cost(0, 0);
  const auto consider = [&](double x1, double x2) {
    const double c = cost(x1, x2);
    if (c < best) {
      best = c;
      best1 = x1;
      best2 = x2;
    }
  };
  if (det > 0) {
    const double x1 = (h22 * b1 - h12 * b2) / det, x2 = (h11 * b2 - h12 * b1) / det;
    if (std::abs(x1) <= q.u1_max && std::abs(x2) <= q.u2_max) {
      *u1 = x1;
      *u2 = x2;
      return;
    }
  }
  // The optimum lies on the box's boundary: each edge's 1-D optimum (clamped: corners included).
  for (double s : {-1.0, 1.0}) {
    const double x1 = s * q.u1_max;
    consider(x1, h22 > 0 ? clamp2((b2 - h12 * x1) / h22) : 0.0);
    const double x2 = s * q.u2_max;
    consider(h11 > 0 ? clamp1((b1 - h12 * x2) / h11) : 0.0, x2);
  }
  *u1 = best1;
  *u2 = best2;
}

MsmcController::MsmcController(const MsmcConfig& config, std::string name)
    : config_(config), name_(std::move(name)) {}

void MsmcController::Reset(const VehicleParamsd& nominal) {
  p_ = nominal;
  reference_ = std::make_unique<ReferenceModel>(p_, config_.reference_time_constant_s,
                                                config_.reference_roll_steer,
                                                config_.reference_bicycle_dynamics);
  observer_ = std::make_unique<SideslipObserver>(p_, config_.observer);
  slip_ = std::make_unique<SlipController>(p_, config_.slip);
  friction_ = std::make_unique<FrictionBelief>(p_, config_.friction);
  applied_ = ActuatorCommand();
  yaw_rate_filtered_ = 0.0;
  sustained_yaw_rate_ = 0.0;
  brakes_engaged_ = config_.brake_engage_radps <= 0.0;
}

ActuatorCommand MsmcController::Step(const Measurement& m, double dt_s, ControllerDiagnostics* d) {
  const ObserverOutput est =
      observer_->Update(m, YawMomentOfBrakes(p_, applied_), friction_->Before(m), dt_s);
  const double delta_front = m.delta_driver_rad + applied_.afs_rad;
  const double mu =
      friction_->After(m, {est.beta_rad, est.fy_front_N, est.fy_rear_N, delta_front}, dt_s);
  const double beta = config_.use_true_beta ? m.truth.beta_rad : est.beta_rad;
  const double beta_dot = config_.use_true_beta ? m.truth.beta_dot_radps : est.beta_dot_radps;
  const double vx = std::max(m.vx_mps, p_.min_speed_mps);
  const double tau_r = config_.yaw_rate_filter_time_constant_s;
  yaw_rate_filtered_ += yaw_rate_blend_(dt_s, tau_r) * (m.yaw_rate_radps - yaw_rate_filtered_);
  const double r = yaw_rate_filtered_;
  const ReferenceOutput ref = reference_->Step(m.delta_driver_rad, vx, mu, dt_s);
  const BicycleForces f = NominalBicycleForces(p_, beta, r, vx, m.delta_driver_rad, m.ax_mps2, mu);

  const bool bounded = config_.mode == CoordinationMode::kBoundedBeta;
  const bool yaw_channel = bounded && config_.sideslip_channel == SideslipChannel::kYawRate;
  const double bound = ref.beta_bound_rad;
  const double s1 = bounded ? beta - std::clamp(beta, -bound, bound) : beta - ref.beta_rad;
  const bool outside = bounded && s1 != 0.0;
  const double zeta1 = bounded ? 0.0 : ref.beta_dot_radps;
  const double t1 = std::tanh(s1 / config_.phi1_rad);
  // The yaw-rate channel lowers the tracked yaw rate by K1*tanh(S1/phi1): with beta_dot = ay/vx - r
  // that makes S1 decay at K1 (its derivative is left out of zeta2).
  const double r_tracked = ref.yaw_rate_radps + (yaw_channel ? config_.k1_radps * t1 : 0.0);
  // The friction-drop reserve (header): a car that keeps yawing beyond the ceiling has its target
  // capped there, and no deadband.
  // Off (reserve_friction 0), none of it is computed.
  double ceiling = std::numeric_limits<double>::infinity();
  bool above_ceiling = false;
  if (config_.reserve_friction > 0.0) {
    ceiling = config_.reserve_friction * p_.gravity_mps2 / vx +
              std::sqrt(2.0 * config_.reserve_yaw_decel_radps2 *
                        std::max(config_.reserve_sideslip_rad - std::abs(beta), 0.0));
    sustained_yaw_rate_ += sustained_blend_(dt_s, config_.reserve_time_constant_s) *
                           (std::abs(r) - sustained_yaw_rate_);
    above_ceiling = sustained_yaw_rate_ > ceiling;
  }
  const double r_target = above_ceiling ? std::clamp(r_tracked, -ceiling, ceiling) : r_tracked;
  const double error = r - r_target;
  // Understeer (the car yaws less than its target: error against the target's sign) has its own
  // band: a car lags its reference in every quick transient, which is no instability.
  const bool understeer = error * r_target < 0.0;
  // Both bands are shares of the adhesion-limited yaw rate 0.85*mu*g/vx (eq. 23 at the belief): the
  // same share is a wide band on a dry road and a narrow one on ice.
  const double r_limit = 0.85 * mu * p_.gravity_mps2 / vx;
  const double db = above_ceiling ? 0.0
                                  : r_limit * (understeer ? config_.understeer_deadband_share
                                                          : config_.oversteer_deadband_share);
  const double s2 = error - std::clamp(error, -db, db);
  const double zeta2 = ref.yaw_rate_dot_radps2;
  const double t2 = std::tanh(s2 / config_.phi2_radps);
  const double v1 = zeta1 - f.f1_radps - (yaw_channel ? 0.0 : config_.k1_radps * t1);
  const double v2 = zeta2 - f.f2_radps2 - config_.k2_radps2 * t2;

  const double m_vx = p_.mass_kg * vx, izz = p_.yaw_inertia_kgm2, a = p_.cg_to_front_axle_m;
  const double c_axle = 2.0 * p_.front_cornering_stiffness_N_per_rad;  // AFS steers the front
  // The AFS's reaching term on the switching curve of its rate limit (header): at most the yaw
  // acceleration it can take back, reversing at q*R (b*q*R rad/s^3), by the time S2 is zero.
  const bool rate_curve = bounded && config_.afs_rate_share > 0.0;
  double v2_afs = v2;
  if (rate_curve) {
    const double b = a * c_axle / izz;  // yaw acceleration per rad of AFS
    const double cap = std::sqrt(2.0 * b * config_.afs_rate_share *
                                 config_.limits.afs_rate_max_radps * std::abs(s2));
    v2_afs = zeta2 - f.f2_radps2 - std::clamp(config_.k2_radps2 * t2, -cap, cap);
  }
  const double chi =
      CoordinationConfig::Chi(config_.coordination.Coefficients(p_, mu, vx), beta, beta_dot);
  const double rho = config_.coordination.Rho(chi);
  const bool afs_only = config_.coordination.rho_fixed && rho <= 0.0;
  const bool dyc_only = config_.coordination.rho_fixed && rho >= 1.0;
  // Brake engagement with hysteresis on the yaw-rate error (header).
  if (config_.brake_engage_radps > 0.0) {
    if (std::abs(error) > config_.brake_engage_radps || outside) {
      brakes_engaged_ = true;
    } else if (std::abs(error) < config_.brake_release_ratio * config_.brake_engage_radps) {
      brakes_engaged_ = false;
    }
  }
  const double u1_max = dyc_only ? 0.0 : c_axle * config_.limits.afs_max_rad;
  const double u2_max =
      afs_only || !brakes_engaged_
          ? 0.0
          : 0.5 * p_.track_width_m * config_.limits.brake_max_Nm / p_.wheel_radius_m;

  double u1 = 0, u2 = 0;         // the upper layer's U
  double afs_force = 0, mz = 0;  // what goes to the actuators
  if (bounded) {
    AllocationProblem q;
    q.ws1 = (outside && !yaw_channel ? config_.beta_weight : 0.0) * m_vx;
    q.ws2 = izz;
    q.g11 = 1.0 / m_vx;
    q.g21 = a / izz;
    q.g22 = 1.0 / izz;
    q.v1 = v1;
    q.v2 = v2_afs;
    q.wu1 = (rho + config_.allocation_epsilon) / c_axle;
    q.wu2 = (1.0 - rho + config_.allocation_epsilon) /
            (0.5 * p_.track_width_m * config_.dyc_reference_force_N);
    q.u1_max = u1_max;
    q.u2_max = u2_max;
    SolveAllocation(q, &u1, &u2);
    if (v2_afs != v2) {
      // The brakes answer the uncapped law, the AFS's share fixed: the exact 1-D optimum of the
      // same weighted problem in U2, clamped to its box.
      const double a21 = q.ws2 * q.g21, a22 = q.ws2 * q.g22;
      const double h22 = a22 * a22 + q.wu2 * q.wu2;
      u2 = h22 > 0.0 ? std::clamp(a22 * (q.ws2 * v2 - a21 * u1) / h22, -u2_max, u2_max) : 0.0;
    }
    // Beyond the sideslip bound nothing yaws the car into the spin: a moment out of it has the
    // sign of S1 (Mz > 0 raises r, and beta_dot = ay/vx - r falls). The brakes' moment is cut to
    // zero, and the AFS's a*U1 to at most cancelling the brakes'.
    if (outside) {
      if (u2 * s1 < 0.0) u2 = 0.0;
      if ((a * u1 + u2) * s1 < 0.0) u1 = -u2 / a;
    }
    // Within the yaw-rate deadband the car is left alone: the whole upper layer (its equivalent
    // control included) fades in over a second band width, and acts fully beyond the sideslip
    // bound.
    if (db > 0.0 && !outside) {
      const double w = std::clamp((std::abs(error) - db) / db, 0.0, 1.0);
      u1 *= w;
      u2 *= w;
    }
    afs_force = u1;
    mz = u2;
  } else {
    if (config_.gain_placement == GainPlacement::kInside) {
      u1 = m_vx * v1;
      u2 = -a * m_vx * v1 + izz * v2;
    } else {  // eq. 49 as printed, with the gains scaled by G_hat^-1's diagonal
      const double w1 = zeta1 - f.f1_radps, w2 = zeta2 - f.f2_radps2;
      u1 = m_vx * w1 - m_vx * config_.k1_radps * t1;
      u2 = -a * m_vx * w1 + izz * w2 - izz * config_.k2_radps2 * t2;
    }
    const bool paper = config_.mode == CoordinationMode::kPaper;
    afs_force = std::clamp(paper ? (1.0 - rho) * u1 : u1, -u1_max, u1_max);
    mz = std::clamp(paper ? rho * u2 : u2, -u2_max, u2_max);
  }

  ActuatorCommand command;
  command.afs_rad = afs_force / c_axle;
  LowerLayerContext context;
  context.beta_rad = beta;
  context.delta_front_rad = delta_front;
  context.mu = mu;
  command.brake_torque_Nm = slip_->Step(mz, m, context, dt_s, d);

  if (d != nullptr) {
    d->s1 = s1;
    d->s2 = s2;
    d->chi = chi;
    d->rho = rho;
    d->u1_N = u1;
    d->u2_Nm = u2;
    d->mz_cmd_Nm = mz;
    d->beta_est_rad = est.beta_rad;
    d->beta_dot_est_radps = est.beta_dot_radps;
    d->mu_belief = mu;
    d->yaw_rate_target_radps = r_target;
  }
  return command;
}

}  // namespace yawlab
