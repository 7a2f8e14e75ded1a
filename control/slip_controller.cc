#include "control/slip_controller.h"

#include <algorithm>
#include <cmath>

#include "control/nominal_model.h"
#include "model/tire.h"

namespace yawlab {

SlipController::SlipController(const VehicleParamsd& nominal, const SlipControllerConfig& config)
    : p_(nominal), config_(config) {}

void SlipController::Reset() {
  lambda_d_filtered_.fill(0.0);
  lambda_d_raw_.fill(0.0);
  active_.fill(false);
}

std::array<double, kNumWheels> SlipController::Step(double mz_Nm, const Measurement& m,
                                                    const LowerLayerContext& context, double dt_s,
                                                    ControllerDiagnostics* diagnostics) {
  std::array<double, kNumWheels> torque{};
  std::array<double, kNumWheels> share{};
  if (std::abs(mz_Nm) >= config_.min_yaw_moment_Nm) {
    const bool right = mz_Nm > 0.0;  // a moment toward a right turn brakes the right side
    const int rear = right ? kRr : kRl, front = right ? kFr : kFl;
    const bool oversteer = mz_Nm * m.yaw_rate_radps <= 0.0;
    share[front] = oversteer ? config_.front_share_oversteer : config_.front_share_understeer;
    share[rear] = 1.0 - share[front];
  }

  const double vx = std::max(m.vx_mps, p_.min_speed_mps);
  const double r = m.yaw_rate_radps;
  const double a = p_.cg_to_front_axle_m, b = p_.cg_to_rear_axle_m, half_t = 0.5 * p_.track_width_m;
  const AxleLoads axle = NominalAxleLoads(p_, m.ax_mps2);
  const double lateral_transfer = p_.mass_kg * m.ay_mps2 * p_.cg_height_m / p_.track_width_m;
  const double blend = blend_(dt_s, config_.slip_filter_time_constant_s);

  for (int i = 0; i < kNumWheels; ++i) {
    if (share[i] <= 0.0) {
      active_[i] = false;
      lambda_d_raw_[i] = lambda_d_filtered_[i] = 0.0;
      continue;
    }
    const bool front = IsFront(i), left = IsLeft(i);
    const double roll_share =
        front ? p_.front_roll_stiffness_ratio : 1.0 - p_.front_roll_stiffness_ratio;
    const double load = std::max(0.5 * (front ? axle.front_N : axle.rear_N) +
                                     (left ? 1.0 : -1.0) * roll_share * lateral_transfer,
                                 0.0);
    const double alpha = front ? context.delta_front_rad - context.beta_rad - a * r / vx
                               : -context.beta_rad + b * r / vx;
    const double tan_alpha = std::tan(alpha);
    const double v = std::max(vx + (left ? half_t : -half_t) * r, p_.min_speed_mps);
    const double force = share[i] * std::abs(mz_Nm) / half_t;  // eq. 52: |Fx_d| = 2|Mz|/T

    lambda_d_raw_[i] = DugoffBrakingSlipFor(p_, IsFront(i), force, load, tan_alpha, context.mu, vx,
                                            config_.MaxSlip(i), lambda_d_raw_[i]);
    // Measured slip (eq. 15).
    const double rim = p_.wheel_radius_m * m.omega_radps[i];
    const double lambda = rim < v ? rim / v - 1.0 : 1.0 - v / std::max(rim, p_.min_speed_mps);
    if (!active_[i]) {  // a newly braked wheel: the filtered target starts where the wheel is
      lambda_d_filtered_[i] = std::min(lambda, 0.0);
      active_[i] = true;
    }
    const double lambda_d_dot =
        (lambda_d_raw_[i] - lambda_d_filtered_[i]) / config_.slip_filter_time_constant_s;
    lambda_d_filtered_[i] += blend * (lambda_d_raw_[i] - lambda_d_filtered_[i]);
    const double lambda_d = lambda_d_filtered_[i];

    const double ft_hat =
        DugoffForces(AxleTire(p_, IsFront(i)), lambda, tan_alpha, load, context.mu, vx)
            .longitudinal_N;
    const double s3 = lambda - lambda_d;
    const double demanded = lambda_d_dot - config_.k3_per_s * std::tanh(s3 / config_.phi3) +
                            (1.0 + lambda) * m.ax_mps2 / v;
    torque[i] = std::max(0.0, -p_.wheel_radius_m * ft_hat -
                                  p_.wheel_inertia_kgm2 * v / p_.wheel_radius_m * demanded);
    if (diagnostics != nullptr) diagnostics->lambda_d[i] = lambda_d;
  }
  return torque;
}

}  // namespace yawlab
