#include "control/mac.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "model/scenario.h"

namespace yawlab {
namespace {
// What counts as "the actuator did not reach its command" in Applied(): the actuator model's
// Slew() returns current + (target - current), which can differ from target by rounding only.
constexpr double kAfsSaturationTolerance_rad = 1e-7;
constexpr double kBrakeSaturationTolerance_Nm = 1e-3;
}  // namespace

const char* MacAllocationName(MacAllocation allocation) {
  switch (allocation) {
    case MacAllocation::kPaper:
      return "paper";
    case MacAllocation::kFull:
      return "full";
  }
  return "?";
}

LinearBicycleModel MakeLinearBicycleModel(const VehicleParamsd& p, double cf, double cr,
                                          double vx_mps) {
  const double a = p.cg_to_front_axle_m, b = p.cg_to_rear_axle_m;
  const double m = p.mass_kg, izz = p.yaw_inertia_kgm2;
  const double vx = std::max(std::abs(vx_mps), p.min_speed_mps);
  LinearBicycleModel out;
  out.a11 = -(cf + cr) / (m * vx);
  out.a12 = (b * cr - a * cf) / (m * vx * vx) - 1.0;
  out.a21 = (b * cr - a * cf) / izz;
  out.a22 = -(a * a * cf + b * b * cr) / (izz * vx);
  out.e1 = cf / (m * vx);
  out.e2 = a * cf / izz;
  out.b11 = cf / (m * vx);
  out.b21 = a * cf / izz;
  out.b22 = 1.0 / izz;
  return out;
}

ModelFollowingInput SolveModelFollowing(const LinearBicycleModel& s, double beta, double r,
                                        double beta_m, double r_m, double beta_m_dot,
                                        double r_m_dot, double delta, double k_beta, double k_r) {
  const double v1 =
      beta_m_dot - (s.a11 * beta + s.a12 * r) - s.e1 * delta - k_beta * (beta - beta_m);
  const double v2 = r_m_dot - (s.a21 * beta + s.a22 * r) - s.e2 * delta - k_r * (r - r_m);
  // B is lower triangular: b11*ddelta = v1, b21*ddelta + b22*Mz = v2.
  ModelFollowingInput u;
  u.ddelta_rad = v1 / s.b11;
  u.mz_Nm = (v2 - s.b21 * u.ddelta_rad) / s.b22;
  return u;
}

AxleStiffnessEstimator::AxleStiffnessEstimator(const VehicleParamsd& nominal,
                                               const MacConfig& config)
    : a_m_(nominal.cg_to_front_axle_m),
      b_m_(nominal.cg_to_rear_axle_m),
      gamma_f_(config.gamma_front_per_rad2_s),
      gamma_r_(config.gamma_rear_per_rad2_s),
      kappa_(config.normalisation_per_rad2),
      nominal_(2.0 * nominal.cornering_stiffness_N_per_rad),
      lo_(config.min_stiffness_factor * nominal_),
      hi_(config.max_stiffness_factor * nominal_) {
  Reset();
}

void AxleStiffnessEstimator::Reset() { cf_ = cr_ = std::clamp(nominal_, lo_, hi_); }

void AxleStiffnessEstimator::Update(const StiffnessRegression& x, double dt_s) {
  // Phi = [af, ar; a*af, -b*ar], e = y - Phi*theta.
  const double af = x.alpha_front_rad, ar = x.alpha_rear_rad;
  const double e1 = x.force_N - (af * cf_ + ar * cr_);
  const double e2 = x.moment_Nm - (a_m_ * af * cf_ - b_m_ * ar * cr_);
  const double phi_sq = af * af * (1.0 + a_m_ * a_m_) + ar * ar * (1.0 + b_m_ * b_m_);
  const double scale = dt_s / (1.0 + kappa_ * phi_sq);
  cf_ = std::clamp(cf_ + scale * gamma_f_ * af * (e1 + a_m_ * e2), lo_, hi_);
  cr_ = std::clamp(cr_ + scale * gamma_r_ * ar * (e1 - b_m_ * e2), lo_, hi_);
}

MacController::MacController(const MacConfig& config, std::string name)
    : config_(config), name_(std::move(name)) {
  Reset(Scenario{});
}

void MacController::Reset(const Scenario& scenario) {
  p_ = scenario.vehicle;
  reference_ = std::make_unique<ReferenceModel>(p_, config_.reference_time_constant_s);
  observer_ = std::make_unique<SideslipObserver>(p_, config_.observer);
  slip_ = std::make_unique<SlipController>(p_, config_.slip);
  estimator_ = std::make_unique<AxleStiffnessEstimator>(p_, config_);
  commanded_ = applied_ = ActuatorCommand{};
  saturated_ = false;
  filter_started_ = false;
  filtered_ = StiffnessRegression{};
  adapted_samples_ = 0;
}

void MacController::Applied(const ActuatorCommand& applied) {
  bool saturated = std::abs(applied.afs_rad - commanded_.afs_rad) > kAfsSaturationTolerance_rad;
  for (int i = 0; i < kNumWheels; ++i) {
    saturated = saturated || std::abs(applied.brake_torque_Nm[i] - commanded_.brake_torque_Nm[i]) >
                                 kBrakeSaturationTolerance_Nm;
  }
  saturated_ = saturated;
  applied_ = applied;
}

ActuatorCommand MacController::Step(const Measurement& m, double dt_s, ControllerDiagnostics* d) {
  const double mu = config_.friction_belief < 0.0 ? m.truth.mu[kFl] : config_.friction_belief;
  const double mz_brake = YawMomentOfBrakes(p_, applied_);
  const ObserverOutput est = observer_->Update(m, mz_brake, mu, dt_s);
  const double beta = config_.use_true_beta ? m.truth.beta_rad : est.beta_rad;
  const double beta_dot = config_.use_true_beta ? m.truth.beta_dot_radps : est.beta_dot_radps;
  const double vx = m.vx_mps, r = m.yaw_rate_radps;
  const ReferenceOutput ref = reference_->Step(m.delta_driver_rad, vx, mu, dt_s);
  const double a = p_.cg_to_front_axle_m, b = p_.cg_to_rear_axle_m;

  // 1. Estimation. The slip angles of the motion just measured: the front wheels carried the
  // driver's angle plus the AFS applied over the last sample.
  if (vx > config_.min_adaptation_speed_mps) {
    const double delta_f = m.delta_driver_rad + applied_.afs_rad;
    StiffnessRegression raw;
    raw.force_N = p_.mass_kg * m.ay_mps2;
    raw.moment_Nm = -mz_brake;  // Izz*r_dot is added after the filter (it is filtered already)
    raw.alpha_front_rad = delta_f - beta - a * r / vx;
    raw.alpha_rear_rad = -beta + b * r / vx;
    const double tau = config_.observer.yaw_accel_time_constant_s;
    const double blend = config_.regressor_filter && filter_started_ && tau > 0.0
                             ? 1.0 - std::exp(-dt_s / tau)
                             : 1.0;
    filtered_.force_N += blend * (raw.force_N - filtered_.force_N);
    filtered_.moment_Nm += blend * (raw.moment_Nm - filtered_.moment_Nm);
    filtered_.alpha_front_rad += blend * (raw.alpha_front_rad - filtered_.alpha_front_rad);
    filtered_.alpha_rear_rad += blend * (raw.alpha_rear_rad - filtered_.alpha_rear_rad);
    filter_started_ = true;
    StiffnessRegression sample = filtered_;
    sample.moment_Nm += p_.yaw_inertia_kgm2 * est.yaw_accel_radps2;
    const double excitation = std::hypot(sample.alpha_front_rad, sample.alpha_rear_rad);
    if (config_.adaptation && excitation > config_.min_excitation_rad &&
        !(config_.freeze_on_saturation && saturated_)) {
      estimator_->Update(sample, dt_s);
      ++adapted_samples_;
    }
  } else {
    filter_started_ = false;  // restart the filter from the first sample above the speed
  }
  const double cf = estimator_->front_N_per_rad(), cr = estimator_->rear_N_per_rad();

  // 2. Model following on the certainty-equivalence model.
  const LinearBicycleModel model = MakeLinearBicycleModel(p_, cf, cr, vx);
  const double delta = m.delta_driver_rad;
  double beta_m = ref.beta_rad, beta_m_dot = ref.beta_dot_radps;
  if (config_.bounded_beta) {
    beta_m = std::clamp(beta, -ref.beta_bound_rad, ref.beta_bound_rad);
    beta_m_dot = model.a11 * beta + model.a12 * r + model.e1 * delta;
  }
  ModelFollowingInput u =
      SolveModelFollowing(model, beta, r, beta_m, ref.yaw_rate_radps, beta_m_dot,
                          ref.yaw_rate_dot_radps2, delta, config_.k_beta_per_s, config_.k_r_per_s);
  const bool active = vx > config_.min_control_speed_mps && !config_.adapt_only;
  if (!active) u = ModelFollowingInput{0.0, 0.0};

  // 3. Coordination.
  const double chi = config_.coordination.Chi(beta, beta_dot);
  const double rho = config_.coordination.Rho(chi);
  double afs = u.ddelta_rad, mz = u.mz_Nm;
  if (config_.allocation == MacAllocation::kPaper) {
    afs *= 1.0 - rho;
    mz *= rho;
  }

  ActuatorCommand command;
  command.afs_rad = afs;
  LowerLayerContext context;
  context.beta_rad = beta;
  context.delta_front_rad = m.delta_driver_rad + applied_.afs_rad;
  context.mu = mu;
  command.brake_torque_Nm = slip_->Step(mz, m, context, dt_s, d);
  commanded_ = command;

  if (d != nullptr) {
    d->s1 = beta - beta_m;
    d->s2 = r - ref.yaw_rate_radps;
    d->chi = chi;
    d->rho = rho;
    d->u1_N = cf * u.ddelta_rad;
    d->u2_Nm = u.mz_Nm;
    d->mz_cmd_Nm = mz;
    d->beta_est_rad = beta;
    d->beta_dot_est_radps = beta_dot;
  }
  return command;
}

}  // namespace yawlab
