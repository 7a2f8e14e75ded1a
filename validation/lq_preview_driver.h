// A path-tracking driver with the car's own dynamics: discrete linear-quadratic control with
// preview of the path's curvature (docs/validation.md, "The LQ preview driver"), a
// sim/simulator.h `Driver`.
//
// The model the driver holds of the car, in path coordinates (the CG's foot point on the path at
// station s, signed lateral offset e_y positive to the right, heading error e_psi = psi - theta,
// theta the path's direction there, kappa its curvature): the linear single-track car with the
// nominal vehicle's axle cornering stiffnesses Cf, Cr, mass, yaw inertia, axle distances a, b and
// steady roll steer, at the current speed v, plus the driver's own first-order steering lag tau:
//   z = [vy, r, e_y, e_psi, delta],   u = the road-wheel angle the driver aims for
//   m (vy' + v r) = Cf alpha_f + Cr alpha_r,   Iz r' = a Cf alpha_f - b Cr alpha_r
//   alpha_f = delta - (vy + a r) / v + K_rsf phi,   alpha_r = -(vy - b r) / v + K_rsr phi
//   e_y' = vy + v e_psi,   e_psi' = r - v kappa(s),   delta' = (u - delta) / tau
// with phi = -k_phi v r (k_phi = m_s h_c / (K_theta - m_s g h_c), steady roll at ay ~ v r),
// discretised exactly (zero-order hold) at sample_time_s: z+ = A z + B u + E kappa. The cost sums
//   e_y^2 + (v t_h)^2 e_chi^2 + steer_weight * u^2,   e_chi = e_psi + vy / v (the course error;
//   t_h = heading_time_s: a course error weighs as the offset it makes in t_h)
// and the optimal control for a known curvature ahead is
//   u_k = -K z_k - sum_{j=0..N-1} h_j kappa(s_k + j v T),
//   h_j = (R + B'PB)^-1 B' (A - BK)'^j P E,   K = (R + B'PB)^-1 B'PA
// with P from the discrete Riccati equation and N = preview_time_s / T. The gains are designed for
// the speed they are used at, anew whenever it has moved by more than redesign_speed_step_mps. The
// command is recomputed every sample_time_s and held; the steering wheel follows it through the
// lag.
#pragma once

#include <vector>

#include "sim/simulator.h"
#include "validation/driver_model.h"

namespace yawlab {

struct LqPreviewDriverConfig {
  double sample_time_s = 0.02;
  double preview_time_s = 1.5;
  double steer_weight_per_rad2 = 0.3;  // R, against a unit weight on the lateral offset (1/m^2)
  double heading_time_s = 0.1;         // t_h: the course error's weight (v t_h)^2
  double steer_lag_s = 0.1;            // the driver's neuromuscular lag (as PreviewDriver's)
  double redesign_speed_step_mps = 0.5;
  double max_steer_sw_deg = 720.0;
  bool hold_speed = true;        // false: zero drive torque from the start
  double coast_from_x_m = 1e30;  // zero drive torque once the CG's ground X reaches this
  SpeedHolderConfig speed;
};

// The gains of one design: the state feedback K and the curvature preview gains h_j.
struct LqPreviewGains {
  double speed_mps = 0.0;
  std::vector<double> feedback;  // K, over [vy, r, e_y, e_psi, delta]
  std::vector<double> preview;   // h_j, j = 0 .. N - 1 (rad of road wheel per 1/m)
};
// Designs the driver for `vehicle` at `speed_mps` (needs speed_mps > 0).
LqPreviewGains DesignLqPreview(const VehicleParamsd& vehicle, double speed_mps,
                               const LqPreviewDriverConfig& config);

class LqPreviewDriver final : public Driver {
 public:
  LqPreviewDriver(Path path, const LqPreviewDriverConfig& config = {});
  void Reset(const Scenario& scenario) override;
  DriverCommand Command(double t_s, const Stated& x) override;
  // The CG's signed lateral offset from the path at the last command (positive right).
  double last_cg_offset_m() const { return cg_offset_m_; }

 private:
  Path path_;
  LqPreviewDriverConfig config_;
  SteerAndSpeed output_;
  VehicleParamsd vehicle_;
  LqPreviewGains gains_;
  double target_sw_deg_ = 0.0;
  double next_sample_t_s_ = 0.0;
  int hint_ = -1;
  double cg_offset_m_ = 0.0;
};

}  // namespace yawlab
