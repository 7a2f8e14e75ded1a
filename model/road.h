// Road friction as a function of time, ground position and wheel (docs/model.md, "Road friction").
//
// One small value type covers the maps the scenarios need:
//   uniform    mu everywhere
//   time_step  mu_before until switch_time_s, mu_after from then on (the ice entry of section 4.3)
//   zones      mu by ground X: the zone with the largest start_x_m <= X applies (first zone's mu
//              before it)
// and each can be made split-mu: the left wheels see `mu`, the right wheels `right_factor * mu`
// (right_factor = 1 for a uniform road).
#pragma once

#include <string>
#include <vector>

namespace yawlab {

struct FrictionZone {
  double start_x_m = 0.0;
  double mu = 1.0;
};

struct FrictionMap {
  enum class Kind { kUniform, kTimeStep, kZones };
  Kind kind = Kind::kUniform;
  double mu = 1.0;                  // uniform: friction_coefficient; time_step: before the switch
  double mu_after = 1.0;            // time_step: from switch_time_s on
  double switch_time_s = 0.0;       // time_step
  std::vector<FrictionZone> zones;  // zones, sorted by start_x_m
  double right_factor = 1.0;        // split-mu: right wheels see right_factor * mu

  // Friction under a wheel at time t_s and ground position x_m (left or right side).
  double At(double t_s, double x_m, bool left_wheel) const;
  // The friction a reference model would believe: the left-side (or uniform) value at (t, x).
  double Nominal(double t_s, double x_m) const { return At(t_s, x_m, true); }
  static const char* KindName(Kind kind);
};

inline double FrictionMap::At(double t_s, double x_m, bool left_wheel) const {
  double value = mu;
  switch (kind) {
    case Kind::kUniform:
      break;
    case Kind::kTimeStep:
      value = t_s < switch_time_s ? mu : mu_after;
      break;
    case Kind::kZones:
      value = zones.empty() ? mu : zones.front().mu;
      for (const FrictionZone& z : zones) {
        if (x_m >= z.start_x_m) value = z.mu;
      }
      break;
  }
  return left_wheel ? value : value * right_factor;
}

inline const char* FrictionMap::KindName(Kind kind) {
  switch (kind) {
    case Kind::kUniform:
      return "uniform";
    case Kind::kTimeStep:
      return "time_step";
    case Kind::kZones:
      return "zones";
  }
  return "?";
}

}  // namespace yawlab
