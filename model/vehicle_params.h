// Vehicle parameters of the 8-DOF model: Table 1 of the paper (Muhammad et al., "Coordination of
// Active Front Steering and Direct Yaw Control Systems Using MIMO Sliding Mode Control"), plus the
// few numerical constants our [decision]s add (model/dynamics.h, docs/model.md).
//
// One struct, templated on the scalar so the same parameters drive the simulator (double) and the
// Ceres fitter (ceres::Jet). SI units throughout, the unit in every name. One field list, Visit(),
// drives loading, saving, range checking and packing a subset into an optimizer vector.
#pragma once

namespace yawlab {

// The value part of a scalar: itself for double, the .a member of a ceres::Jet (found by ADL).
inline double ToDouble(double x) { return x; }
template <class J>
double ToDouble(const J& jet) {
  return jet.a;
}

// What the field list says about each field besides its name: the physical range a file may give,
// the unit and a one-line description. Ranges are generous physical limits, not tuning bounds.
struct FieldInfo {
  double min;
  double max;
  const char* unit;
  const char* doc;
};

// Which wheels a drive torque turns (the simulator's drive_torque_Nm, per driven wheel, and the
// fit's prescribed-speed drive force). kAll is what yawlab has always done.
enum class DrivenAxle : int { kFront = 0, kRear = 1, kAll = 2 };
inline const char* DrivenAxleName(DrivenAxle axle) {
  return axle == DrivenAxle::kFront ? "front" : axle == DrivenAxle::kRear ? "rear" : "all";
}
// Whether `wheel` (model/state.h order: fl, fr, rl, rr) is driven.
inline bool IsDrivenWheel(DrivenAxle axle, int wheel) {
  return axle == DrivenAxle::kAll || (axle == DrivenAxle::kFront) == (wheel < 2);
}

// Old keys a vehicle file (or a scenario's plant_factors) may still give: each stands for both
// axles' fields, set to the same value (the paper's car has equal axles). Giving one together with
// either of its axle keys is an error.
struct FieldShorthand {
  const char* name;
  const char* front;
  const char* rear;
};
inline constexpr FieldShorthand kFieldShorthands[] = {
    {"cornering_stiffness_N_per_rad", "front_cornering_stiffness_N_per_rad",
     "rear_cornering_stiffness_N_per_rad"},
    {"longitudinal_stiffness_N", "front_longitudinal_stiffness_N",
     "rear_longitudinal_stiffness_N"}};

template <class T>
struct VehicleParams {
  // Mass and geometry (Table 1).
  T mass_kg = T(1280.0);            // m: total mass
  T sprung_mass_kg = T(1160.0);     // m_s: sprung mass
  T cg_to_front_axle_m = T(1.203);  // a
  T cg_to_rear_axle_m = T(1.217);   // b
  T track_width_m = T(1.33);        // T (front and rear)
  T cg_height_m = T(0.5);           // h: CG height, used in load transfer (eq. 18)
  T roll_arm_m = T(0.2);            // h_c (= h_s in eqs. 2, 4): sprung CG to roll axis
  T yaw_inertia_kgm2 = T(2500.0);   // I_zz
  T roll_inertia_kgm2 = T(750.0);   // I_xx_s (I_xz_s = 0, Assumption 1)
  T wheel_radius_m = T(0.3);        // R_w
  T wheel_inertia_kgm2 = T(2.1);    // I_w
  // Tire (Dugoff, eqs. 12-14) and tire lag (eq. 19), per axle (Table 1: the same on both).
  T front_cornering_stiffness_N_per_rad = T(40000.0);  // C_alpha, per front tire
  T rear_cornering_stiffness_N_per_rad = T(40000.0);   // C_alpha, per rear tire
  T front_longitudinal_stiffness_N = T(50000.0);       // C_lambda, per front tire (N per unit slip)
  T rear_longitudinal_stiffness_N = T(50000.0);        // C_lambda, per rear tire
  T road_adhesion_reduction_s_per_m = T(0.015);        // epsilon_r
  T relaxation_length_m = T(0.3);                      // RL_y
  // Roll (eqs. 4, 10, 11, 18).
  T front_roll_stiffness_ratio = T(0.444);   // K_RSF
  T front_roll_steer_rad_per_rad = T(-0.2);  // K_rsf
  T rear_roll_steer_rad_per_rad = T(0.2);    // K_rsr
  T roll_stiffness_Nm_per_rad = T(45000.0);  // K_theta
  T roll_damping_Nms_per_rad = T(2600.0);    // C_theta
  // Aero (eq. 7) and environment.
  T drag_coefficient = T(0.3);         // C_d
  T air_density_kg_per_m3 = T(1.206);  // rho_a
  T frontal_area_m2 = T(2.51);         // A_f
  T gravity_mps2 = T(9.81);            // g
  // Driver interface (section 4): road-wheel angle = steering-wheel angle / ratio.
  T steering_ratio = T(20.0);
  // Steering actuator between the command (driver / ratio + AFS) and the front road wheels: a
  // transport delay, then a first-order lag (model/dynamics.h, sim/simulator.cc). Both 0 for
  // the paper's car: the road wheels follow the command exactly.
  T steering_delay_s = T(0.0);
  T steering_lag_time_constant_s = T(0.0);
  // [decision] numerical constants (docs/model.md, "Modelling decisions").
  T min_speed_mps = T(0.5);                  // v_min in every division by a speed
  T accel_filter_time_constant_s = T(0.02);  // first-order filter of ax, ay for load transfer

  // Not a number (so not in Visit, never fitted): which axle a drive torque turns.
  DrivenAxle driven_axle = DrivenAxle::kAll;

  T wheelbase_m() const { return cg_to_front_axle_m + cg_to_rear_axle_m; }

  // Calls v(name, field, info) for every field, in file order.
  template <class Visitor>
  void Visit(Visitor&& v) {
    VisitImpl(*this, v);
  }
  template <class Visitor>
  void Visit(Visitor&& v) const {
    VisitImpl(*this, v);
  }

  // The same parameters on another scalar (Pinocchio's model.cast<AD>()): a Jet copy for the
  // fitter.
  template <class U>
  VehicleParams<U> cast() const {
    // Both visits walk the same list in the same order, so the i-th field maps to the i-th field.
    double values[kFieldCount] = {};
    int i = 0;
    Visit([&](const char*, const T& value, const FieldInfo&) { values[i++] = ToDouble(value); });
    VehicleParams<U> out;
    out.driven_axle = driven_axle;
    i = 0;
    out.Visit([&](const char*, U& field, const FieldInfo&) { field = U(values[i++]); });
    return out;
  }

  static constexpr int kFieldCount = 31;

 private:
  template <class Self, class Visitor>
  static void VisitImpl(Self& p, Visitor& v) {
    v("mass_kg", p.mass_kg, FieldInfo{100, 50000, "kg", "total mass m"});
    v("sprung_mass_kg", p.sprung_mass_kg, FieldInfo{50, 50000, "kg", "sprung mass m_s"});
    v("cg_to_front_axle_m", p.cg_to_front_axle_m, FieldInfo{0.2, 5, "m", "CG to front axle a"});
    v("cg_to_rear_axle_m", p.cg_to_rear_axle_m, FieldInfo{0.2, 5, "m", "CG to rear axle b"});
    v("track_width_m", p.track_width_m, FieldInfo{0.5, 3, "m", "track width T"});
    v("cg_height_m", p.cg_height_m, FieldInfo{0.1, 3, "m", "CG height h"});
    v("roll_arm_m", p.roll_arm_m, FieldInfo{0, 2, "m", "sprung CG to roll axis h_c"});
    v("yaw_inertia_kgm2", p.yaw_inertia_kgm2, FieldInfo{50, 500000, "kg*m^2", "yaw inertia I_zz"});
    v("roll_inertia_kgm2", p.roll_inertia_kgm2,
      FieldInfo{10, 200000, "kg*m^2", "sprung-mass roll inertia I_xx_s"});
    v("wheel_radius_m", p.wheel_radius_m, FieldInfo{0.1, 1.5, "m", "wheel radius R_w"});
    v("wheel_inertia_kgm2", p.wheel_inertia_kgm2,
      FieldInfo{0.1, 100, "kg*m^2", "wheel spin inertia I_w"});
    v("front_cornering_stiffness_N_per_rad", p.front_cornering_stiffness_N_per_rad,
      FieldInfo{1000, 1000000, "N/rad", "cornering stiffness C_alpha per front tire"});
    v("rear_cornering_stiffness_N_per_rad", p.rear_cornering_stiffness_N_per_rad,
      FieldInfo{1000, 1000000, "N/rad", "cornering stiffness C_alpha per rear tire"});
    v("front_longitudinal_stiffness_N", p.front_longitudinal_stiffness_N,
      FieldInfo{1000, 2000000, "N", "longitudinal stiffness C_lambda per front tire"});
    v("rear_longitudinal_stiffness_N", p.rear_longitudinal_stiffness_N,
      FieldInfo{1000, 2000000, "N", "longitudinal stiffness C_lambda per rear tire"});
    v("road_adhesion_reduction_s_per_m", p.road_adhesion_reduction_s_per_m,
      FieldInfo{0, 0.05, "s/m", "Dugoff friction reduction epsilon_r"});
    v("relaxation_length_m", p.relaxation_length_m,
      FieldInfo{0.01, 3, "m", "lateral relaxation length RL_y"});
    v("front_roll_stiffness_ratio", p.front_roll_stiffness_ratio,
      FieldInfo{0, 1, "1", "front share of roll stiffness K_RSF"});
    v("front_roll_steer_rad_per_rad", p.front_roll_steer_rad_per_rad,
      FieldInfo{-1, 1, "rad/rad", "front roll steer K_rsf"});
    v("rear_roll_steer_rad_per_rad", p.rear_roll_steer_rad_per_rad,
      FieldInfo{-1, 1, "rad/rad", "rear roll steer K_rsr"});
    v("roll_stiffness_Nm_per_rad", p.roll_stiffness_Nm_per_rad,
      FieldInfo{1000, 5000000, "N*m/rad", "roll stiffness K_theta"});
    v("roll_damping_Nms_per_rad", p.roll_damping_Nms_per_rad,
      FieldInfo{0, 500000, "N*m*s/rad", "roll damping C_theta"});
    v("drag_coefficient", p.drag_coefficient, FieldInfo{0, 3, "1", "aero drag coefficient C_d"});
    v("air_density_kg_per_m3", p.air_density_kg_per_m3,
      FieldInfo{0, 2, "kg/m^3", "air density rho_a"});
    v("frontal_area_m2", p.frontal_area_m2, FieldInfo{0, 20, "m^2", "frontal area A_f"});
    v("gravity_mps2", p.gravity_mps2, FieldInfo{9, 10.5, "m/s^2", "gravitational acceleration"});
    v("steering_ratio", p.steering_ratio,
      FieldInfo{1, 50, "1", "steering-wheel to road-wheel angle ratio"});
    v("steering_delay_s", p.steering_delay_s,
      FieldInfo{0, 0.5, "s", "steering actuator transport delay"});
    v("steering_lag_time_constant_s", p.steering_lag_time_constant_s,
      FieldInfo{0, 1, "s", "steering actuator first-order lag time constant"});
    v("min_speed_mps", p.min_speed_mps,
      FieldInfo{0.01, 5, "m/s", "v_min: floor of every speed in a denominator"});
    v("accel_filter_time_constant_s", p.accel_filter_time_constant_s,
      FieldInfo{0.001, 1, "s", "time constant of the ax, ay filter for load transfer"});
  }
};

using VehicleParamsd = VehicleParams<double>;

}  // namespace yawlab
