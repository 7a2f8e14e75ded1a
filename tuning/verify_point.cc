#include "tuning/verify_point.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/dynamics.h"
#include "model/tire.h"

namespace yawlab::verify_detail {

double SafeRatio(double numerator, double denominator) {
  return denominator > 0.0 ? numerator / denominator : std::numeric_limits<double>::infinity();
}

void BetaAndRate(const Stated& x, const Stated& xd, double* beta, double* beta_dot) {
  const double vx = x[kVx], vy = x[kVy];
  const double speed_sq = vx * vx + vy * vy;
  *beta = std::atan2(vy, vx);
  *beta_dot = speed_sq > 0.0 ? (vx * xd[kVy] - vy * xd[kVx]) / speed_sq : 0.0;
}

UpperResult EvaluateUpper(const VehicleParamsd& nominal, const VehicleParamsd& plant,
                          const MsmcConfig& c, double margin, const UpperInputs& in) {
  UpperResult r;
  const double vt = std::max(in.vx_true_mps, plant.min_speed_mps);
  const double f1 = in.beta_dot_radps - in.u1_N / (plant.mass_kg * vt);
  const double f2 = in.yaw_accel_radps2 -
                    (plant.cg_to_front_axle_m * in.u1_N + in.u2_Nm) / plant.yaw_inertia_kgm2;
  r.e[0] = f1 - in.fhat.f1_radps;
  r.e[1] = f2 - in.fhat.f2_radps2;
  r.z[0] = in.zeta1_radps - in.fhat.f1_radps;
  r.z[1] = in.zeta2_radps2 - in.fhat.f2_radps2;
  // Delta = G_true G_hat^-1 - I, the 2x2 product in closed form (exact zeros where they belong).
  const double mh_vh = nominal.mass_kg * in.vx_controller_mps;
  r.delta[0][0] = mh_vh / (plant.mass_kg * vt) - 1.0;
  r.delta[0][1] = 0.0;
  r.delta[1][0] =
      (plant.cg_to_front_axle_m - nominal.cg_to_front_axle_m) * mh_vh / plant.yaw_inertia_kgm2;
  r.delta[1][1] = nominal.yaw_inertia_kgm2 / plant.yaw_inertia_kgm2 - 1.0;
  // K_eff: the gains as they act in zeta units; P = (I + Delta) K_eff.
  const double k1 = c.k1_radps, k2 = c.k2_radps2;
  const double c21 = c.gain_placement == GainPlacement::kOutside
                         ? nominal.cg_to_front_axle_m * mh_vh / nominal.yaw_inertia_kgm2
                         : 0.0;
  const double(&d)[2][2] = r.delta;
  const double p12 = d[0][1] * k2;
  const double p21 = (d[1][0] + (1.0 + d[1][1]) * c21) * k1;
  const double diagonal_per_gain[2] = {1.0 + d[0][0] + d[0][1] * c21, 1.0 + d[1][1]};
  r.off_diagonal[0] = std::abs(p12);
  r.off_diagonal[1] = std::abs(p21);
  for (int j = 0; j < 2; ++j) {
    const double needed = std::abs(r.e[j]) + std::abs(d[j][0]) * std::abs(r.z[0]) +
                          std::abs(d[j][1]) * std::abs(r.z[1]) + r.off_diagonal[j];
    r.requirement[j] = SafeRatio(needed, diagonal_per_gain[j] - margin);
    r.requirement_no_eta[j] = SafeRatio(needed, diagonal_per_gain[j]);
  }
  return r;
}

double ControllerSlip(const VehicleParamsd& n, int i, double vx_mps, double r_radps,
                      double omega_radps, double* v_hat) {
  const double vx = std::max(vx_mps, n.min_speed_mps);
  const double half_t = 0.5 * n.track_width_m;
  *v_hat = std::max(vx + (IsLeft(i) ? half_t : -half_t) * r_radps, n.min_speed_mps);
  const double rim = n.wheel_radius_m * omega_radps;
  return rim < *v_hat ? rim / *v_hat - 1.0 : 1.0 - *v_hat / std::max(rim, n.min_speed_mps);
}

namespace {

// What the slip controller believes about wheel i: its slip, wheel speed and longitudinal force
// (nominal Dugoff at its load, slip-angle and friction estimates; slip_controller.cc).
struct NominalWheel {
  double lambda, v_mps, force_N;
};
NominalWheel ControllerWheel(int i, const SlipEstimate& s) {
  const VehicleParamsd& n = *s.nominal;
  NominalWheel w;
  w.lambda = ControllerSlip(n, i, s.vx_mps, s.yaw_rate_radps, s.omega_radps, &w.v_mps);
  const bool front = IsFront(i);
  const double vx_c = std::max(s.vx_mps, n.min_speed_mps);
  const AxleLoads axle = NominalAxleLoads(n, s.ax_mps2);
  const double lateral_transfer = n.mass_kg * s.ay_mps2 * n.cg_height_m / n.track_width_m;
  const double roll_share =
      front ? n.front_roll_stiffness_ratio : 1.0 - n.front_roll_stiffness_ratio;
  const double load = std::max(0.5 * (front ? axle.front_N : axle.rear_N) +
                                   (IsLeft(i) ? 1.0 : -1.0) * roll_share * lateral_transfer,
                               0.0);
  const double alpha =
      front ? s.delta_front_rad - s.beta_rad - n.cg_to_front_axle_m * s.yaw_rate_radps / vx_c
            : -s.beta_rad + n.cg_to_rear_axle_m * s.yaw_rate_radps / vx_c;
  w.force_N =
      DugoffForces(AxleTire(n, front), w.lambda, std::tan(alpha), load, s.mu, vx_c).longitudinal_N;
  return w;
}

}  // namespace

double NominalBrakeYawMoment(const SlipEstimate& base, const Measurement* m, const Stated* x,
                             const std::array<double, kNumWheels>& brake_Nm) {
  const VehicleParamsd& n = *base.nominal;
  double moment = 0.0;
  for (int i = 0; i < kNumWheels; ++i) {
    if (!(brake_Nm[i] > 0.0)) continue;
    SlipEstimate s = base;
    s.omega_radps = m != nullptr ? m->omega_radps[i] : (*x)[kOmega + i];
    const double steer = IsFront(i) ? s.delta_front_rad : 0.0;
    moment += (IsLeft(i) ? 1.0 : -1.0) * ControllerWheel(i, s).force_N * std::cos(steer);
  }
  return 0.5 * n.track_width_m * moment;
}

SlipResult EvaluateSlip(int i, const SlipTruth& t, const SlipEstimate& s, double margin) {
  SlipResult r;
  const VehicleParamsd& p = *t.plant;
  const Stated& x = *t.x;
  const Stated& xd = *t.xd;
  const WheelForces<double>& w = t.out->wheel[i];
  const double omega = x[kOmega + i];
  if (omega <= 0.0) return r;  // a locked wheel: no slip dynamics to speak of
  // True wheel-centre speed in the wheel frame and its derivative (chain rule on eq. 17).
  const bool front = IsFront(i);
  const double xi = front ? p.cg_to_front_axle_m : -p.cg_to_rear_axle_m;
  const double yi = (IsLeft(i) ? -0.5 : 0.5) * p.track_width_m;
  const double u = x[kVx] - x[kR] * yi, v = x[kVy] + x[kR] * xi;
  const double du = xd[kVx] - xd[kR] * yi, dv = xd[kVy] + xd[kR] * xi;
  const double sd = std::sin(w.steer_rad), cd = std::cos(w.steer_rad);
  const double steer_rate =
      (front ? p.front_roll_steer_rad_per_rad : p.rear_roll_steer_rad_per_rad) * x[kP] +
      (front ? t.front_steer_rate_radps : 0.0);
  const double v_xw = u * cd + v * sd, v_yw = -u * sd + v * cd;
  const double v_xw_dot = du * cd + dv * sd + v_yw * steer_rate;
  const double speed = std::max(std::abs(v_xw), p.min_speed_mps);
  const double speed_dot = std::abs(v_xw) > p.min_speed_mps ? std::copysign(v_xw_dot, v_xw) : 0.0;
  const double rw = p.wheel_radius_m, iw = p.wheel_inertia_kgm2;
  const double rim = rw * omega;
  const double torque_free = t.drive_torque_Nm - rw * w.longitudinal_force_N;  // without T_b
  double a3, b3;
  if (rim < speed) {  // braking: lambda = rim/v - 1
    r.lambda_true = rim / speed - 1.0;
    a3 = rw / (iw * speed) * torque_free - (1.0 + r.lambda_true) * speed_dot / speed;
    b3 = -rw / (iw * speed);
  } else {  // driving: lambda = 1 - v/rim
    r.lambda_true = 1.0 - speed / std::max(rim, p.min_speed_mps);
    a3 = -speed_dot / rim + speed * torque_free / (iw * rw * omega * omega);
    b3 = -speed / (iw * rw * omega * omega);
  }
  // The slip controller's model.
  const VehicleParamsd& n = *s.nominal;
  const NominalWheel hat = ControllerWheel(i, s);
  r.lambda_hat = hat.lambda;
  const double rw_n = n.wheel_radius_m, iw_n = n.wheel_inertia_kgm2;
  const double a3_hat =
      -rw_n * rw_n * hat.force_N / (iw_n * hat.v_mps) - (1.0 + hat.lambda) * s.ax_mps2 / hat.v_mps;
  const double b3_hat = -rw_n / (iw_n * hat.v_mps);
  r.e = a3 - a3_hat;
  r.delta = b3 / b3_hat - 1.0;
  r.z = s.lambda_d_dot_per_s - a3_hat;
  const double needed = std::abs(r.e) + std::abs(r.delta) * std::abs(r.z);
  r.requirement = SafeRatio(needed, 1.0 + r.delta - margin);
  r.requirement_no_eta = SafeRatio(needed, 1.0 + r.delta);
  r.valid = true;
  return r;
}

namespace {

// y_dot = [beta_dot, r_dot] of the plant; the steady-state lateral forces in *out.
void OutputRates(const Stated& x, const Inputd& u, const VehicleParamsd& p, double y_dot[2],
                 VehicleOutputs<double>* out) {
  Stated xd;
  Derivative(x, u, p, &xd, out);
  double beta = 0.0;
  BetaAndRate(x, xd, &beta, &y_dot[0]);
  y_dot[1] = xd[kR];
}

}  // namespace

void SplitModelError(const UpperSnapshot& s, int j, VerifyPoint* p) {
  if (!s.valid) return;
  VehicleOutputs<double> out;
  double y0[2], y1[2], y2[2], y3[2];
  const auto settle = [&](Stated* x, const Inputd& u, bool free_rolling, double y[2]) {
    for (int it = 0; it < 3; ++it) {
      OutputRates(*x, u, s.plant, y, &out);
      for (int i = 0; i < kNumWheels; ++i) {
        (*x)[kFs + i] = out.wheel[i].lateral_force_ss_N;
        if (free_rolling) {
          (*x)[kOmega + i] =
              std::max(std::abs(out.wheel[i].wheel_speed_mps), s.plant.min_speed_mps) /
              s.plant.wheel_radius_m;
        }
      }
    }
    OutputRates(*x, u, s.plant, y, &out);
  };
  OutputRates(s.x, s.u, s.plant, y0, &out);
  Stated x1 = s.x;
  for (int i = 0; i < kNumWheels; ++i) x1[kFs + i] = out.wheel[i].lateral_force_ss_N;
  OutputRates(x1, s.u, s.plant, y1, &out);
  Inputd u2 = s.u;
  u2.delta_rw_rad = s.delta_driver_rad;
  Stated x2 = x1;
  settle(&x2, u2, false, y2);
  Inputd u3 = u2;
  u3.brake_torque_Nm = {};
  Stated x3 = x2;
  settle(&x3, u3, true, y3);
  const double vt = std::max(s.x[kVx], s.plant.min_speed_mps);
  const double g_u1[2] = {s.u1_N / (s.plant.mass_kg * vt),
                          s.plant.cg_to_front_axle_m * s.u1_N / s.plant.yaw_inertia_kgm2};
  const double g_u2[2] = {0.0, s.u2_Nm / s.plant.yaw_inertia_kgm2};
  const double beta = std::atan2(s.x[kVy], s.x[kVx]);
  const BicycleForces used = NominalBicycleForces(s.nominal, s.beta_used_rad, s.yaw_rate_radps,
                                                  s.vx_mps, s.delta_driver_rad, s.ax_mps2, s.mu);
  const BicycleForces true_beta = NominalBicycleForces(s.nominal, beta, s.yaw_rate_radps, s.vx_mps,
                                                       s.delta_driver_rad, s.ax_mps2, s.mu);
  const double f_used = j == 0 ? used.f1_radps : used.f2_radps2;
  const double f_true_beta = j == 0 ? true_beta.f1_radps : true_beta.f2_radps2;
  p->error_lag = y0[j] - y1[j];
  p->error_afs = y1[j] - y2[j] - g_u1[j];
  p->error_dyc = y2[j] - y3[j] - g_u2[j];
  p->error_estimation = f_true_beta - f_used;
  p->error_rest = y3[j] - f_true_beta;
}

}  // namespace yawlab::verify_detail
