#include "control/friction_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "control/mu_from_lateral_force.h"
#include "control/nominal_model.h"
#include "model/tire.h"

namespace yawlab {
namespace {

// Measured slip ratio of wheel i (eq. 15) at the wheel centre's speed.
double MeasuredSlip(const VehicleParamsd& p, const Measurement& m, int i) {
  const double half_t = 0.5 * p.track_width_m;
  const double v =
      std::max(m.vx_mps + (IsLeft(i) ? half_t : -half_t) * m.yaw_rate_radps, p.min_speed_mps);
  const double rim = p.wheel_radius_m * m.omega_radps[i];
  return rim < v ? rim / v - 1.0 : 1.0 - v / std::max(rim, p.min_speed_mps);
}

}  // namespace

FrictionEstimator::FrictionEstimator(const VehicleParamsd& nominal,
                                     const FrictionEstimatorConfig& config)
    : p_(nominal), config_(config), min_tan_slip_(std::tan(config.min_slip_angle_rad)) {
  Reset();
}

void FrictionEstimator::Reset() {
  mu_ = std::clamp(config_.initial_mu, config_.min_mu, config_.max_mu);
  used_ = 0.0;
  tan_front_ = tan_rear_ = 0.0;
  evidence_mu_ = std::numeric_limits<double>::quiet_NaN();
  path_ = BisectionPath();
}

double FrictionEstimator::LateralMu(const Measurement& m, double tan_front, double tan_rear,
                                    double vx) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double force = p_.mass_kg * m.ay_mps2;  // Fyf + Fyr: no yaw inertia, no yaw acceleration
  // An axle (two tires), the mean of the two axles: the slip angles are summed below.
  const double c = p_.front_cornering_stiffness_N_per_rad + p_.rear_cornering_stiffness_N_per_rad;
  const double linear = c * (tan_front + tan_rear);
  if (std::abs(tan_front) + std::abs(tan_rear) < 2.0 * min_tan_slip_) {
    return nan;
  }
  if (force * linear <= 0.0) return nan;  // force against the slip angles: no tire explains it
  double lambda[kNumWheels];
  double slack = 0.0;
  for (int i = 0; i < kNumWheels; ++i) {
    lambda[i] = MeasuredSlip(p_, m, i);
    slack += 0.25 * std::abs(lambda[i]);
  }
  slack = 1.0 - std::min(slack, 0.95);
  const double q = std::abs(force) * slack / std::abs(linear);
  if (q >= config_.saturation_share) return nan;  // linear enough: mu is not observable
  // Wheel loads: static, longitudinal and lateral transfer (roll stiffness shares), as the plant.
  const AxleLoads axle = NominalAxleLoads(p_, m.ax_mps2);
  const double transfer = p_.mass_kg * m.ay_mps2 * p_.cg_height_m / p_.track_width_m;
  FourTireLateral tires;  // the slips are fixed: only mu varies
  for (int i = 0; i < kNumWheels; ++i) {
    const bool front = IsFront(i);
    const double share =
        front ? p_.front_roll_stiffness_ratio : 1.0 - p_.front_roll_stiffness_ratio;
    // SAE: ay > 0 (a right turn) loads the left wheels.
    tires.load_N[i] = std::max(
        0.5 * (front ? axle.front_N : axle.rear_N) + (IsLeft(i) ? 1.0 : -1.0) * share * transfer,
        0.0);
  }
  const DugoffParams<double> tire_front = AxleTire(p_, true), tire_rear = AxleTire(p_, false);
  for (int i = 0; i < kNumWheels; ++i) {
    tires.slips[i] = DugoffSlips(IsFront(i) ? tire_front : tire_rear, lambda[i],
                                 IsFront(i) ? tan_front : tan_rear, vx);
  }
  return MuForLateralForce(tires, std::abs(force), config_.min_mu, config_.max_mu, &path_);
}

double FrictionEstimator::Update(const Measurement& m, const FrictionEvidence& e, double dt_s) {
  const double g = p_.gravity_mps2;
  const double used = std::hypot(m.ax_mps2, m.ay_mps2) / g;
  used_ += used_blend_(dt_s, config_.used_friction_time_constant_s) * (used - used_);

  const double vx = std::max(m.vx_mps, p_.min_speed_mps);
  const double a = p_.cg_to_front_axle_m, b = p_.cg_to_rear_axle_m;
  const double r = m.yaw_rate_radps;
  // The tire lag of eq. 19, tau = RL/vx (exact for an input held over the sample).
  const double lag = 1.0 - std::exp(-dt_s * vx / p_.relaxation_length_m);
  tan_front_ += lag * (std::tan(e.delta_front_rad - e.beta_rad - a * r / vx) - tan_front_);
  tan_rear_ += lag * (std::tan(-e.beta_rad + b * r / vx) - tan_rear_);
  evidence_mu_ = LateralMu(m, tan_front_, tan_rear_, vx);
  if (std::isfinite(evidence_mu_)) {
    mu_ += track_(dt_s, config_.tracking_time_constant_s) * (evidence_mu_ - mu_);
  } else {
    mu_ += rise_(dt_s, config_.rise_time_constant_s) * (config_.max_mu - mu_);
  }
  mu_ = std::clamp(std::max(mu_, std::min(used_, config_.max_mu)), config_.min_mu, config_.max_mu);
  return mu_;
}

const char* FrictionSourceName(FrictionSource source) {
  switch (source) {
    case FrictionSource::kEstimated:
      return "estimated";
    case FrictionSource::kTrue:
      return "true";
    case FrictionSource::kFixed:
      return "fixed";
  }
  return "?";
}

double FrictionBelief::Before(const Measurement& m) const {
  switch (config_.source) {
    case FrictionSource::kTrue:
      return m.truth.mu[kFl];
    case FrictionSource::kFixed:
      return config_.fixed_mu;
    case FrictionSource::kEstimated:
      break;
  }
  return estimator_.mu();
}

double FrictionBelief::After(const Measurement& m, const FrictionEvidence& evidence, double dt_s) {
  if (config_.source != FrictionSource::kEstimated) return Before(m);
  return estimator_.Update(m, evidence, dt_s);
}

}  // namespace yawlab
