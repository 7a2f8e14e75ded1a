#include "control/mac.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "control/msmc.h"
#include "control/nominal_model.h"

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
    case MacAllocation::kWeighted:
      return "weighted";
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
  out.er1 = cr / (m * vx);
  out.er2 = -b * cr / izz;
  out.b11 = cf / (m * vx);
  out.b21 = a * cf / izz;
  out.b22 = 1.0 / izz;
  return out;
}

ModelFollowingDemand MakeModelFollowingDemand(const LinearBicycleModel& s,
                                              const ModelFollowingTarget& t, double k_beta,
                                              double k_r) {
  ModelFollowingDemand v;
  v.v1_radps = t.beta_m_dot_radps - (s.a11 * t.beta_rad + s.a12 * t.r_radps) -
               s.e1 * t.delta_front_rad - s.er1 * t.delta_rear_rad -
               k_beta * (t.beta_rad - t.beta_m_rad);
  v.v2_radps2 = t.r_m_dot_radps2 - (s.a21 * t.beta_rad + s.a22 * t.r_radps) -
                s.e2 * t.delta_front_rad - s.er2 * t.delta_rear_rad -
                k_r * (t.r_radps - t.r_m_radps);
  return v;
}

ModelFollowingInput SolveModelFollowing(const LinearBicycleModel& s,
                                        const ModelFollowingDemand& v) {
  // B is lower triangular: b11*ddelta = v1, b21*ddelta + b22*Mz = v2.
  ModelFollowingInput u;
  u.ddelta_rad = v.v1_radps / s.b11;
  u.mz_Nm = (v.v2_radps2 - s.b21 * u.ddelta_rad) / s.b22;
  return u;
}

AxleStiffnessEstimator::AxleStiffnessEstimator(const VehicleParamsd& nominal,
                                               const MacConfig& config)
    : a_m_(nominal.cg_to_front_axle_m),
      b_m_(nominal.cg_to_rear_axle_m),
      gamma_f_(config.gamma_front_per_rad2_s),
      gamma_r_(config.gamma_rear_per_rad2_s),
      kappa_(config.normalisation_per_rad2),
      // One nominal for both axles: their mean (2 * C per axle for the paper's car).
      nominal_(nominal.front_cornering_stiffness_N_per_rad +
               nominal.rear_cornering_stiffness_N_per_rad),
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
  Reset(VehicleParamsd{});
}

void MacController::Reset(const VehicleParamsd& nominal) {
  p_ = nominal;
  reference_ = std::make_unique<ReferenceModel>(p_, config_.reference_time_constant_s);
  observer_ = std::make_unique<SideslipObserver>(p_, config_.observer);
  slip_ = std::make_unique<SlipController>(p_, config_.slip);
  estimator_ = std::make_unique<AxleStiffnessEstimator>(p_, config_);
  friction_ = std::make_unique<FrictionBelief>(p_, config_.friction);
  commanded_ = applied_ = ActuatorCommand{};
  saturated_ = false;
  filter_started_ = false;
  filtered_ = StiffnessRegression{};
  roll_rad_ = roll_rate_radps_ = 0.0;
  beta_correction_rad_ = 0.0;
  yaw_rate_filtered_ = 0.0;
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

// Nominal roll (eqs. 2, 4 driven by the measured ay), semi-implicit Euler:
//   Ixx*p_dot = -ms*hs*ay + ms*g*hs*sin(phi) - K_theta*phi - C_theta*p.
// Returns the roll acceleration of the step.
double MacController::StepNominalRoll(double ay_mps2, double dt_s) {
  const double ms_hs = p_.sprung_mass_kg * p_.roll_arm_m;
  const double roll_accel =
      (-ms_hs * ay_mps2 + ms_hs * p_.gravity_mps2 * std::sin(roll_rad_) -
       p_.roll_stiffness_Nm_per_rad * roll_rad_ - p_.roll_damping_Nms_per_rad * roll_rate_radps_) /
      p_.roll_inertia_kgm2;
  roll_rate_radps_ += dt_s * roll_accel;
  roll_rad_ += dt_s * roll_rate_radps_;
  return roll_accel;
}

// The stiffness estimation from the slip angles of the motion just measured: the front wheels
// carried the driver's angle plus the AFS applied over the last sample (and the roll steer).
void MacController::Adapt(const Measurement& m, double beta, double roll, double force_N,
                          double mz_brake, double yaw_accel_radps2, double dt_s) {
  const double vx = m.vx_mps, r = m.yaw_rate_radps;
  const double a = p_.cg_to_front_axle_m, b = p_.cg_to_rear_axle_m;
  if (vx > config_.min_adaptation_speed_mps) {
    const double delta_f = m.delta_driver_rad + applied_.afs_rad;
    StiffnessRegression raw;
    raw.force_N = force_N;
    raw.moment_Nm = -mz_brake;  // Izz*r_dot is added after the filter (it is filtered already)
    raw.alpha_front_rad = delta_f + p_.front_roll_steer_rad_per_rad * roll - beta - a * r / vx;
    raw.alpha_rear_rad = p_.rear_roll_steer_rad_per_rad * roll - beta + b * r / vx;
    const double blend = config_.regressor_filter && filter_started_
                             ? regressor_blend_(dt_s, config_.observer.yaw_accel_time_constant_s)
                             : 1.0;
    filtered_.force_N += blend * (raw.force_N - filtered_.force_N);
    filtered_.moment_Nm += blend * (raw.moment_Nm - filtered_.moment_Nm);
    filtered_.alpha_front_rad += blend * (raw.alpha_front_rad - filtered_.alpha_front_rad);
    filtered_.alpha_rear_rad += blend * (raw.alpha_rear_rad - filtered_.alpha_rear_rad);
    filter_started_ = true;
    StiffnessRegression sample = filtered_;
    sample.moment_Nm += p_.yaw_inertia_kgm2 * yaw_accel_radps2;
    const double excitation = std::hypot(sample.alpha_front_rad, sample.alpha_rear_rad);
    if (config_.adaptation && excitation > config_.min_excitation_rad &&
        !(config_.freeze_on_saturation && saturated_)) {
      estimator_->Update(sample, dt_s);
      ++adapted_samples_;
    }
  } else {
    filter_started_ = false;  // restart the filter from the first sample above the speed
  }
}

ActuatorCommand MacController::Step(const Measurement& m, double dt_s, ControllerDiagnostics* d) {
  const double mz_brake = YawMomentOfBrakes(p_, applied_);
  const ObserverOutput est = observer_->Update(m, mz_brake, friction_->Before(m), dt_s);
  const double mu = friction_->After(
      m, {est.beta_rad, est.fy_front_N, est.fy_rear_N, m.delta_driver_rad + applied_.afs_rad},
      dt_s);
  const double vx = m.vx_mps, r = m.yaw_rate_radps;
  const double a = p_.cg_to_front_axle_m, b = p_.cg_to_rear_axle_m, l = a + b;
  const double ms_hs = p_.sprung_mass_kg * p_.roll_arm_m;

  const double roll = roll_rad_;
  const double roll_accel = config_.roll_compensation ? StepNominalRoll(m.ay_mps2, dt_s) : 0.0;
  // Sum of the axle forces and the rear one from the measured motion (with the roll inertia term
  // that m*ay leaves out, eq. 2).
  const double force_N = p_.mass_kg * m.ay_mps2 + ms_hs * roll_accel;
  const double moment_Nm = p_.yaw_inertia_kgm2 * est.yaw_accel_radps2 - mz_brake;

  // The observer's estimate, rebased on the estimated rear stiffness and the roll model (header,
  // section 1): the correction c follows c_dot = w*(beta_model_mac - beta_model_obs - c)/tau.
  double beta = est.beta_rad, beta_dot = est.beta_dot_radps;
  if (config_.observer_correction && vx >= config_.observer.min_speed_mps) {
    const double fy_rear = (a * force_N - moment_Nm) / l;
    const double alpha_rear = ParabolicAxleSlipAngle(fy_rear, estimator_->rear_N_per_rad(),
                                                     NominalAxleLoads(p_, m.ax_mps2).rear_N, mu);
    const double beta_model = p_.rear_roll_steer_rad_per_rad * roll + b * r / vx - alpha_rear;
    const double rate = est.model_weight *
                        (beta_model - est.beta_model_rad - beta_correction_rad_) /
                        config_.observer.blend_time_constant_s;
    beta_correction_rad_ += dt_s * rate;
    beta += beta_correction_rad_;
    beta_dot += rate;
  } else {
    beta_correction_rad_ = 0.0;
  }
  const double beta_est = beta, beta_dot_est = beta_dot;
  if (config_.use_true_beta) {
    beta = m.truth.beta_rad;
    beta_dot = m.truth.beta_dot_radps;
  }

  // 1. Estimation.
  Adapt(m, beta, roll, force_N, mz_brake, est.yaw_accel_radps2, dt_s);
  const double cf = estimator_->front_N_per_rad(), cr = estimator_->rear_N_per_rad();

  // 2. Model following on the certainty-equivalence model (with the optionally filtered r).
  yaw_rate_filtered_ +=
      yaw_rate_blend_(dt_s, config_.yaw_rate_filter_time_constant_s) * (r - yaw_rate_filtered_);
  const double r_c = yaw_rate_filtered_;
  const ReferenceOutput ref = reference_->Step(m.delta_driver_rad, vx, mu, dt_s);
  const LinearBicycleModel model = MakeLinearBicycleModel(p_, cf, cr, vx);
  ModelFollowingTarget target;
  target.beta_rad = beta;
  target.r_radps = r_c;
  target.beta_m_rad = ref.beta_rad;
  target.beta_m_dot_radps = ref.beta_dot_radps;
  target.r_m_radps = ref.yaw_rate_radps;
  target.r_m_dot_radps2 = ref.yaw_rate_dot_radps2;
  target.delta_front_rad = m.delta_driver_rad + p_.front_roll_steer_rad_per_rad * roll;
  target.delta_rear_rad = p_.rear_roll_steer_rad_per_rad * roll;
  const bool outside = std::abs(beta) > ref.beta_bound_rad;
  if (config_.bounded_beta) {
    target.beta_m_rad = std::clamp(beta, -ref.beta_bound_rad, ref.beta_bound_rad);
    // Outside the bound: the clamp's derivative (the bound is held). Inside: the model's own
    // sideslip rate, so that the row asks nothing of the inputs.
    target.beta_m_dot_radps = outside ? 0.0
                                      : model.a11 * beta + model.a12 * r_c +
                                            model.e1 * target.delta_front_rad +
                                            model.er1 * target.delta_rear_rad;
  }
  const ModelFollowingDemand v =
      MakeModelFollowingDemand(model, target, config_.k_beta_per_s, config_.k_r_per_s);

  // 3. Coordination.
  const double chi = CoordinationConfig::Chi(
      config_.coordination.Coefficients(p_, mu, std::max(vx, p_.min_speed_mps)), beta, beta_dot);
  const double rho = config_.coordination.Rho(chi);
  ModelFollowingInput u{0.0, 0.0};  // the upper layer's input (before the paper split)
  double afs = 0.0, mz = 0.0;       // what goes to the actuators
  if (config_.allocation == MacAllocation::kWeighted) {
    AllocationProblem q;
    // Rows scaled to N and N*m as in MSMC: W_s = diag(w_beta*m*vx, Izz).
    const double w_beta = !config_.bounded_beta || outside ? config_.beta_weight : 0.0;
    q.ws1 = w_beta * p_.mass_kg * std::max(vx, p_.min_speed_mps);
    q.ws2 = p_.yaw_inertia_kgm2;
    q.g11 = model.b11;
    q.g21 = model.b21;
    q.g22 = model.b22;
    q.v1 = v.v1_radps;
    q.v2 = v.v2_radps2;
    q.wu1 = rho + config_.allocation_epsilon;
    q.wu2 = (1.0 - rho + config_.allocation_epsilon) /
            (0.5 * p_.track_width_m * config_.dyc_reference_force_N);
    q.u1_max = config_.limits.afs_max_rad;
    q.u2_max = 0.5 * p_.track_width_m * config_.limits.brake_max_Nm / p_.wheel_radius_m;
    SolveAllocation(q, &u.ddelta_rad, &u.mz_Nm);
    afs = u.ddelta_rad;
    mz = u.mz_Nm;
  } else {
    u = SolveModelFollowing(model, v);
    const bool paper = config_.allocation == MacAllocation::kPaper;
    afs = paper ? (1.0 - rho) * u.ddelta_rad : u.ddelta_rad;
    mz = paper ? rho * u.mz_Nm : u.mz_Nm;
  }
  if (!(vx > config_.min_control_speed_mps) || config_.adapt_only) {
    u = ModelFollowingInput{0.0, 0.0};
    afs = mz = 0.0;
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
    d->s1 = beta - target.beta_m_rad;
    d->s2 = r_c - ref.yaw_rate_radps;
    d->chi = chi;
    d->rho = rho;
    d->u1_N = cf * u.ddelta_rad;
    d->u2_Nm = u.mz_Nm;
    d->mz_cmd_Nm = mz;
    d->beta_est_rad = beta_est;
    d->beta_dot_est_radps = beta_dot_est;
    d->mu_belief = mu;
    d->yaw_rate_target_radps = ref.yaw_rate_radps;
  }
  return command;
}

}  // namespace yawlab
