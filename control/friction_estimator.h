// Road friction estimate from what the car measures: no controller reads the true mu.
//
// Contract. Each sample takes the observer's axle forces (from the measured ay and yaw
// acceleration), its sideslip estimate, the measured yaw rate, ax, wheel speeds and the front
// road-wheel angle, and returns mu_hat in [min_mu, max_mu].
//
// How. The measured lateral force m*ay (= Fyf + Fyr: it needs neither the yaw inertia nor the yaw
// acceleration, whose errors dominate an axle-by-axle split in fast steering) is compared with the
// linear force of the slip angles (eq. 29 with the estimated beta, each tan(alpha) passed through
// the tire's own lag of eq. 19, tau = relaxation_length/vx):
//   q = |m*ay| (1 - |lambda|) / |C_f tan(alpha_f) + C_r tan(alpha_r)|
// Where q < saturation_share the tires are clearly non-linear (nominal stiffness and mass may be
// 15-20 % off, which alone moves q by that much) and mu is observable: it is the mu at which the
// nominal Dugoff tires (wheel loads with longitudinal and lateral transfer, measured slip ratios)
// give m*ay, the answer of a bisection (control/mu_from_lateral_force.h). The estimate tracks that
// value with tracking_time_constant_s; without evidence it returns toward max_mu with
// rise_time_constant_s (a car driven below its limit says nothing about the limit). It is never
// below the friction the car is measurably using, sqrt(ax^2 + ay^2)/g, filtered.
#pragma once

#include "control/controller.h"
#include "control/mu_from_lateral_force.h"
#include "model/first_order_filter.h"
#include "model/vehicle_params.h"

namespace yawlab {

struct FrictionEstimatorConfig {
  double initial_mu = 1.0;  // belief before any evidence, and the value it returns toward
  double max_mu = 1.0;
  double min_mu = 0.1;
  double saturation_share = 0.6;           // q below this: the axle is saturated, mu is observable
  double min_slip_angle_rad = 0.01;        // smaller slip angles say nothing about mu
  double tracking_time_constant_s = 0.05;  // toward a trusted estimate
  double rise_time_constant_s = 1.5;       // back toward max_mu without evidence
  double used_friction_time_constant_s = 0.05;  // filter of sqrt(ax^2 + ay^2)/g
};

// What the estimator needs from the observer and the controller for one sample.
struct FrictionEvidence {
  double beta_rad = 0;
  double fy_front_N = 0;  // axle forces from the measured motion (observer)
  double fy_rear_N = 0;
  double delta_front_rad = 0;  // road-wheel angle applied (driver + AFS)
};

// Where a controller's friction belief comes from: the estimator above (the default), the
// plant's true mu under the front-left wheel (the paper's assumption, kept to reproduce it), or a
// fixed value.
enum class FrictionSource { kEstimated, kTrue, kFixed };
const char* FrictionSourceName(FrictionSource source);

struct FrictionBeliefConfig {
  FrictionSource source = FrictionSource::kEstimated;
  double fixed_mu = 1.0;  // kFixed only
  FrictionEstimatorConfig estimator;
};

class FrictionEstimator {
 public:
  FrictionEstimator(const VehicleParamsd& nominal, const FrictionEstimatorConfig& config);
  void Reset();
  double Update(const Measurement& m, const FrictionEvidence& evidence, double dt_s);
  double mu() const { return mu_; }
  // The last sample's evidence (NaN where the tires were too linear to say), for tests.
  double evidence_mu() const { return evidence_mu_; }

 private:
  double LateralMu(const Measurement& m, double tan_front, double tan_rear, double vx);

  VehicleParamsd p_;
  FrictionEstimatorConfig config_;
  double min_tan_slip_;  // tan(config_.min_slip_angle_rad), once
  double mu_ = 1.0;
  double used_ = 0.0;
  double evidence_mu_ = 0.0;
  double tan_front_ = 0.0, tan_rear_ = 0.0;  // lagged as the tires lag
  BisectionPath path_;                       // the last inversion's, for the next (a cache)
  FirstOrderBlend track_, rise_, used_blend_;
};

// One controller's friction belief, whatever its source. Before() gives the belief the observer
// uses in this sample (the estimator's last value); After() the belief of this sample once the
// observer's forces are known.
class FrictionBelief {
 public:
  FrictionBelief(const VehicleParamsd& nominal, const FrictionBeliefConfig& config)
      : config_(config), estimator_(nominal, config.estimator) {}
  void Reset() { estimator_.Reset(); }
  double Before(const Measurement& m) const;
  double After(const Measurement& m, const FrictionEvidence& evidence, double dt_s);

 private:
  FrictionBeliefConfig config_;
  FrictionEstimator estimator_;
};

}  // namespace yawlab
