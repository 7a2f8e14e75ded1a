#include "tuning/verify.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <set>

#include "control/nominal_model.h"
#include "model/dynamics.h"
#include "model/io/errors.h"
#include "model/reference_model.h"
#include "model/units.h"
#include "sim/simulator.h"
#include "tuning/verify_point.h"

namespace yawlab {
namespace {

using verify_detail::BetaAndRate;
using verify_detail::ControllerSlip;
using verify_detail::EvaluateSlip;
using verify_detail::EvaluateUpper;
using verify_detail::NominalBrakeYawMoment;
using verify_detail::SafeRatio;
using verify_detail::SlipEstimate;
using verify_detail::SlipResult;
using verify_detail::SlipTruth;
using verify_detail::SnapshotSource;
using verify_detail::SplitModelError;
using verify_detail::UpperInputs;
using verify_detail::UpperResult;
using verify_detail::UpperSnapshot;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kS1 = 0, kS2 = 1, kS3 = 2;
// The eq. 36 target counts as realised by the upper layer when G_hat U is within this share of it.
constexpr double kRealisedTolerance = 0.05;

// Running maxima of one surface.
struct SurfaceAccumulator {
  SurfaceBound* s;
  double off_diagonal_max = 0.0;
  UpperSnapshot k_min_snapshot, l_f_snapshot;

  void Add(const VerifyPoint& p, double requirement_no_eta, double off_diagonal, bool trajectory,
           const SnapshotSource* snapshot) {
    ++s->points;
    if (p.requirement > s->k_configured) ++s->violated_points;
    if (!s->k_min_at.valid || p.requirement > s->k_min) {
      s->k_min = p.requirement;
      s->k_min_at = p;
      s->k_min_at.valid = true;
      if (snapshot != nullptr) k_min_snapshot = snapshot->Take();
    }
    s->k_min_no_eta = std::max(s->k_min_no_eta, requirement_no_eta);
    double& k_part = trajectory ? s->k_min_trajectories : s->k_min_samples;
    k_part = std::max(k_part, p.requirement);
    const double e = std::abs(p.model_error);
    if (!s->l_f_at.valid || e > s->l_f) {
      s->l_f = e;
      s->l_f_at = p;
      s->l_f_at.valid = true;
      if (snapshot != nullptr) l_f_snapshot = snapshot->Take();
    }
    double& l_part = trajectory ? s->l_f_trajectories : s->l_f_samples;
    l_part = std::max(l_part, e);
    if (!s->d_at.valid || std::abs(p.delta) > s->d) {
      s->d = std::abs(p.delta);
      s->d_at = p;
      s->d_at.valid = true;
    }
    if (!s->z_at.valid || std::abs(p.zeta_minus_fhat) > s->z) {
      s->z = std::abs(p.zeta_minus_fhat);
      s->z_at = p;
      s->z_at.valid = true;
    }
    off_diagonal_max = std::max(off_diagonal_max, off_diagonal);
  }
};

struct Context {
  const ControllerSpec* spec;
  const VerifyOptions* options;
  VerifyReport* report;
  SurfaceAccumulator acc[3];
  std::vector<int> brakeable_wheels;

  void AddDelta(const double (&delta)[2][2]) {
    for (int j = 0; j < 2; ++j) {
      for (int k = 0; k < 2; ++k) {
        report->delta_max[j][k] = std::max(report->delta_max[j][k], std::abs(delta[j][k]));
      }
    }
  }
};

// Fills the state part of a point.
VerifyPoint MakePoint(const char* source, const std::string& scenario, const std::string& corner,
                      double vx, double beta, double beta_fhat, double r, double delta_driver,
                      double afs, double mu) {
  VerifyPoint p;
  p.valid = true;
  p.source = source;
  p.scenario = scenario;
  p.corner = corner;
  p.vx_mps = vx;
  p.beta_rad = beta;
  p.beta_fhat_rad = beta_fhat;
  p.yaw_rate_radps = r;
  p.delta_driver_rad = delta_driver;
  p.afs_rad = afs;
  p.mu = mu;
  return p;
}

void AddUpperPoint(Context* c, const VerifyPoint& base, const UpperResult& u, bool trajectory,
                   const SnapshotSource& snapshot) {
  c->AddDelta(u.delta);
  for (int j = 0; j < 2; ++j) {
    VerifyPoint p = base;
    p.model_error = u.e[j];
    p.delta = u.delta[j][j];
    p.zeta_minus_fhat = u.z[j];
    p.requirement = u.requirement[j];
    c->acc[j].Add(p, u.requirement_no_eta[j], u.off_diagonal[j], trajectory, &snapshot);
  }
}

void AddSlipPoint(Context* c, VerifyPoint p, int wheel, const SlipResult& s, double lambda_d,
                  bool trajectory) {
  p.wheel = wheel;
  p.slip_ratio = s.lambda_true;
  p.lambda_d = lambda_d;
  p.model_error = s.e;
  p.delta = s.delta;
  p.zeta_minus_fhat = s.z;
  p.requirement = s.requirement;
  c->report->delta3_max = std::max(c->report->delta3_max, std::abs(s.delta));
  c->acc[kS3].Add(p, s.requirement_no_eta, 0.0, trajectory, nullptr);
}

// ---------------------------------------------------------------------------------------------
// Trajectories: the driver hook reads the plant state at every step; the probe wraps the real
// controller and evaluates each controller sample once the actuators have answered.
class StateTap final : public Driver {
 public:
  explicit StateTap(const Scenario& scenario) : scenario_(scenario) {}
  DriverCommand Command(double t_s, const Stated& x) override {
    t_s_ = t_s;
    x_ = x;
    return {scenario_.steering.SteerSwDeg(t_s), scenario_.drive_torque_Nm};
  }
  double t_s() const { return t_s_; }
  const Stated& x() const { return x_; }

 private:
  const Scenario& scenario_;
  double t_s_ = -1.0;
  Stated x_{};
};

class Probe final : public Controller {
 public:
  Probe(std::unique_ptr<Controller> inner, const Scenario& scenario, const StateTap* tap,
        Context* context, VerifyRun* run)
      : inner_(std::move(inner)),
        scenario_(scenario),
        scenario_name_(run->scenario),
        corner_name_(run->corner),
        plant_(scenario.Plant()),
        tap_(tap),
        context_(context),
        config_(context->spec->msmc),
        run_(run),
        reference_(scenario.vehicle, config_.reference_time_constant_s,
                   config_.reference_roll_steer, config_.reference_bicycle_dynamics) {}

  std::string Name() const override { return inner_->Name(); }
  void Reset(const VehicleParamsd& nominal) override {
    inner_->Reset(nominal);
    reference_.Reset();
    previous_applied_ = ActuatorCommand();
    previous_lambda_d_.fill(std::nan(""));
  }
  ActuatorCommand Step(const Measurement& m, double dt_s, ControllerDiagnostics* d) override {
    const VehicleParamsd& n = scenario_.vehicle;
    const double vx = std::max(m.vx_mps, n.min_speed_mps);
    ControllerDiagnostics local;
    ControllerDiagnostics* diagnostics = d != nullptr ? d : &local;
    command_ = inner_->Step(m, dt_s, diagnostics);
    // The reference as the controller saw it: at its own friction belief.
    const double mu =
        std::isfinite(diagnostics->mu_belief) ? diagnostics->mu_belief : m.truth.mu[kFl];
    reference_output_ = reference_.Step(m.delta_driver_rad, vx, mu, dt_s);
    measurement_ = m;
    diagnostics_ = *diagnostics;
    dt_s_ = dt_s;
    return command_;
  }
  void Applied(const ActuatorCommand& applied) override {
    inner_->Applied(applied);
    Evaluate(applied);
    previous_applied_ = applied;
    previous_lambda_d_ = diagnostics_.lambda_d;
  }

 private:
  void Evaluate(const ActuatorCommand& applied);

  std::unique_ptr<Controller> inner_;
  const Scenario& scenario_;
  std::string scenario_name_, corner_name_;
  VehicleParamsd plant_;
  const StateTap* tap_;
  Context* context_;
  const MsmcConfig& config_;
  VerifyRun* run_;
  ReferenceModel reference_;
  ReferenceOutput reference_output_;
  ActuatorCommand command_, previous_applied_;
  Measurement measurement_;
  ControllerDiagnostics diagnostics_;
  std::array<double, kNumWheels> previous_lambda_d_{};
  double dt_s_ = 0.0;
};

void Probe::Evaluate(const ActuatorCommand& applied) {
  const Measurement& m = measurement_;
  if (tap_->t_s() != m.t_s) {
    throw std::logic_error("verify: the plant state and the controller sample are out of step");
  }
  const VerifyOptions& o = *context_->options;
  const VehicleParamsd& n = scenario_.vehicle;
  const Stated& x = tap_->x();
  Inputd u;
  u.delta_rw_rad = m.delta_driver_rad + applied.afs_rad;
  u.brake_torque_Nm = applied.brake_torque_Nm;
  for (int i = 0; i < kNumWheels; ++i) {
    u.drive_torque_Nm[i] = scenario_.drive_torque_Nm;
    u.mu[i] = m.truth.mu[i];
  }
  Stated xd;
  VehicleOutputs<double> out;
  Derivative(x, u, plant_, &xd, &out);
  double beta = 0.0, beta_dot = 0.0;
  BetaAndRate(x, xd, &beta, &beta_dot);
  run_->peak_beta_rad = std::max(run_->peak_beta_rad, std::abs(beta));
  if (x[kVx] < o.envelope.min_speed_mps || std::abs(beta) > o.envelope.max_beta_rad) {
    if (run_->outside_envelope++ == 0) run_->left_envelope_t_s = m.t_s;
    return;
  }
  ++run_->points;

  // The controller's view.
  const double vx_c = std::max(m.vx_mps, n.min_speed_mps);
  const double mu_c =
      std::isfinite(diagnostics_.mu_belief) ? diagnostics_.mu_belief : m.truth.mu[kFl];
  const double beta_ctrl = config_.use_true_beta ? m.truth.beta_rad : diagnostics_.beta_est_rad;
  const double beta_f = o.fhat_beta == FhatBeta::kTruth ? m.truth.beta_rad : beta_ctrl;
  // The yaw rate the controller used: measured, or after its pre-filter (recovered from S2 and
  // the target it tracked; exact without a deadband).
  const double r_c = config_.yaw_rate_filter_time_constant_s > 0.0
                         ? diagnostics_.s2 + diagnostics_.yaw_rate_target_radps
                         : m.yaw_rate_radps;
  const bool bounded = config_.mode == CoordinationMode::kBoundedBeta;

  UpperInputs in;
  in.beta_dot_radps = beta_dot;
  in.yaw_accel_radps2 = xd[kR];
  in.vx_true_mps = x[kVx];
  const double c_axle_hat = 2.0 * n.front_cornering_stiffness_N_per_rad;  // AFS: the front axle
  in.u1_N = c_axle_hat * applied.afs_rad;
  SlipEstimate view;  // the lower layer's view of the car (its wheel speed goes in per wheel)
  view.nominal = &n;
  view.vx_mps = m.vx_mps;
  view.yaw_rate_radps = m.yaw_rate_radps;
  view.ax_mps2 = m.ax_mps2;
  view.ay_mps2 = m.ay_mps2;
  view.omega_radps = 0.0;
  view.beta_rad = beta_ctrl;
  view.delta_front_rad = m.delta_driver_rad + previous_applied_.afs_rad;
  view.mu = mu_c;
  view.lambda_d_dot_per_s = 0.0;
  in.u2_Nm = NominalBrakeYawMoment(view, &m, nullptr, applied.brake_torque_Nm);
  in.fhat = NominalBicycleForces(n, beta_f, r_c, vx_c, m.delta_driver_rad, m.ax_mps2, mu_c);
  in.vx_controller_mps = vx_c;
  in.zeta1_radps = bounded ? 0.0 : reference_output_.beta_dot_radps;
  in.zeta2_radps2 = reference_output_.yaw_rate_dot_radps2;
  const UpperResult ur = EvaluateUpper(n, plant_, config_, o.margin, in);
  VerifyPoint base = MakePoint("trajectory", scenario_name_, corner_name_, x[kVx], beta, beta_f,
                               x[kR], m.delta_driver_rad, applied.afs_rad, m.truth.mu[kFl]);
  base.t_s = m.t_s;
  const SnapshotSource snapshot{&x,      &u,      &plant_, &n,        m.delta_driver_rad,
                                beta_f,  r_c,     vx_c,    m.ax_mps2, mu_c,
                                in.u1_N, in.u2_Nm};
  AddUpperPoint(context_, base, ur, true, snapshot);

  // Saturation, and whether the upper layer realised the eq. 36 target.
  VerifyReport& report = *context_->report;
  bool saturated = std::abs(applied.afs_rad - command_.afs_rad) > 1e-12;
  for (int i = 0; i < kNumWheels; ++i) {
    saturated =
        saturated || std::abs(applied.brake_torque_Nm[i] - command_.brake_torque_Nm[i]) > 1e-9;
  }
  for (int i = 0; i < kNumWheels; ++i) {
    const double lambda_d = diagnostics_.lambda_d[i];
    saturated = saturated ||
                (std::isfinite(lambda_d) && -lambda_d >= (1.0 - 1e-3) * config_.slip.MaxSlip(i));
  }
  if (saturated) ++report.saturated_points;
  if (std::isfinite(diagnostics_.s1) && std::isfinite(diagnostics_.mz_cmd_Nm)) {
    const double t1 = std::tanh(diagnostics_.s1 / config_.phi1_rad);
    const double t2 = std::tanh(diagnostics_.s2 / config_.phi2_radps);
    const double mh_vh = n.mass_kg * vx_c, a = n.cg_to_front_axle_m, izz = n.yaw_inertia_kgm2;
    const double c21 = config_.gain_placement == GainPlacement::kOutside ? a * mh_vh / izz : 0.0;
    const double v1 = in.zeta1_radps - in.fhat.f1_radps - config_.k1_radps * t1;
    const double v2 =
        in.zeta2_radps2 - in.fhat.f2_radps2 - c21 * config_.k1_radps * t1 - config_.k2_radps2 * t2;
    const double u1 = command_.afs_rad * c_axle_hat, u2 = diagnostics_.mz_cmd_Nm;
    const double g1 = u1 / mh_vh, g2 = (a * u1 + u2) / izz;
    if (std::abs(g1 - v1) <= kRealisedTolerance * std::abs(v1) + 1e-9 &&
        std::abs(g2 - v2) <= kRealisedTolerance * std::abs(v2) + 1e-9) {
      ++report.law_realised_points;
    }
  }

  if (std::isfinite(diagnostics_.mz_cmd_Nm) &&
      std::abs(diagnostics_.mz_cmd_Nm) >= config_.slip.min_yaw_moment_Nm) {
    const double gap = std::abs(in.u2_Nm - diagnostics_.mz_cmd_Nm) / n.yaw_inertia_kgm2;
    ++report.dyc_points;
    report.dyc_gap_max_radps2 = std::max(report.dyc_gap_max_radps2, gap);
    report.dyc_gap_rms_radps2 += gap * gap;  // a sum of squares until the end
  }

  // The braked wheels.
  const double tau = config_.slip.slip_filter_time_constant_s;
  const double blend = tau > 0.0 ? 1.0 - std::exp(-dt_s_ / tau) : 1.0;
  SlipTruth truth{&plant_, &x, &xd, &out, scenario_.drive_torque_Nm, 0.0};
  bool steer_rate_known = false;
  for (int i = 0; i < kNumWheels; ++i) {
    const double lambda_d = diagnostics_.lambda_d[i];
    if (!std::isfinite(lambda_d)) continue;
    if (IsFront(i) && !steer_rate_known) {
      const double h = 1e-4;
      truth.front_steer_rate_radps = (scenario_.steering.SteerSwDeg(m.t_s + h) -
                                      scenario_.steering.SteerSwDeg(std::max(m.t_s - h, 0.0))) /
                                     (m.t_s + h - std::max(m.t_s - h, 0.0)) * kPi / 180.0 /
                                     plant_.steering_ratio;
      steer_rate_known = true;
    }
    SlipEstimate est = view;
    est.omega_radps = m.omega_radps[i];
    // lambda_d_dot as the slip controller computed it: (raw - filtered)/tau, recovered from two
    // consecutive filtered targets; a newly braked wheel's filter starts at min(lambda_hat, 0).
    double before = previous_lambda_d_[i];
    if (!std::isfinite(before)) {
      double v_hat = 0.0;
      before =
          std::min(ControllerSlip(n, i, m.vx_mps, m.yaw_rate_radps, m.omega_radps[i], &v_hat), 0.0);
    }
    est.lambda_d_dot_per_s = tau > 0.0 ? (lambda_d - before) / (blend * tau) : 0.0;
    const SlipResult sr = EvaluateSlip(i, truth, est, o.margin);
    if (sr.valid) AddSlipPoint(context_, base, i, sr, lambda_d, true);
  }
}

// ---------------------------------------------------------------------------------------------
// Sampled states.
constexpr int kQuasiSteadyIterations = 8;

// Completes (vx, beta, r) under the input u to a quasi-steady plant state: lagged lateral forces at
// their steady state, wheels at the given slip (braked_wheel) or rolling freely, load-transfer
// filters at the current accelerations, roll at the equilibrium of eq. 4 with p = p_dot = 0,
//   m (K_theta phi - ms hs g sin(phi)) = -ms hs sum(F_y).
void QuasiSteadyState(const VehicleParamsd& p, double vx, double beta, double r, const Inputd& u,
                      int braked_wheel, double slip, Stated* x, Stated* xd,
                      VehicleOutputs<double>* out) {
  x->fill(0.0);
  (*x)[kVx] = vx;
  (*x)[kVy] = vx * std::tan(beta);
  (*x)[kR] = r;
  for (int i = 0; i < kNumWheels; ++i) (*x)[kOmega + i] = vx / p.wheel_radius_m;
  const double ms_hs = p.sprung_mass_kg * p.roll_arm_m;
  const double roll_den = p.mass_kg * (p.roll_stiffness_Nm_per_rad - ms_hs * p.gravity_mps2);
  for (int it = 0; it < kQuasiSteadyIterations; ++it) {
    Derivative(*x, u, p, xd, out);
    double sum_fy = 0.0;
    for (int i = 0; i < kNumWheels; ++i) {
      const WheelForces<double>& w = out->wheel[i];
      const double lambda = i == braked_wheel ? slip : 0.0;
      (*x)[kOmega + i] = (1.0 + lambda) * std::max(std::abs(w.wheel_speed_mps), p.min_speed_mps) /
                         p.wheel_radius_m;
      (*x)[kFs + i] = w.lateral_force_ss_N;
      sum_fy += w.force_y_N;
    }
    (*x)[kAxF] = out->ax_mps2;
    (*x)[kAyF] = out->ay_mps2;
    const double phi = (*x)[kPhi];
    (*x)[kPhi] =
        roll_den > 0.0
            ? (-ms_hs * sum_fy + p.mass_kg * ms_hs * p.gravity_mps2 * (std::sin(phi) - phi)) /
                  roll_den
            : 0.0;
  }
  Derivative(*x, u, p, xd, out);
}

// The friction values a scenario's road has (both sides of a split-mu road).
std::vector<double> FrictionValues(const FrictionMap& f) {
  std::set<double> values{f.mu};
  if (f.kind == FrictionMap::Kind::kTimeStep) values.insert(f.mu_after);
  for (const FrictionZone& z : f.zones) values.insert(z.mu);
  if (f.right_factor != 1.0) {
    const std::set<double> left = values;
    for (double mu : left) values.insert(mu * f.right_factor);
  }
  return {values.begin(), values.end()};
}

struct CornerList {
  std::vector<UncertaintyCorner> corners;
  bool own_plant = false;  // an empty set: each scenario's own plant
};

VehicleParamsd CornerPlant(const Scenario& s, const CornerList& list, size_t k) {
  return list.own_plant ? s.Plant() : ApplyFactors(s.vehicle, CornerFactors(s, list.corners[k]));
}

void EvaluateSamples(Context* c, const std::vector<Scenario>& scenarios, const CornerList& list) {
  const VerifyOptions& o = *c->options;
  const MsmcConfig& config = c->spec->msmc;
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  const auto pick = [&](size_t n) { return std::min(n - 1, static_cast<size_t>(unit(rng) * n)); };
  std::vector<std::vector<double>> mu_values;
  for (const Scenario& s : scenarios) mu_values.push_back(FrictionValues(s.friction));
  const OperatingEnvelope& env = o.envelope;
  for (int k = 0; k < o.samples; ++k) {
    // Every draw, in a fixed order, whatever is used: the seed alone fixes the states.
    const size_t si = pick(scenarios.size());
    const double vx = uniform(env.min_speed_mps, env.max_speed_mps);
    const double beta = uniform(-env.max_beta_rad, env.max_beta_rad);
    const double r_fraction = uniform(-env.yaw_rate_fraction, env.yaw_rate_fraction);
    const double steer = uniform(-env.max_steer_rad, env.max_steer_rad);
    const double mu0 = mu_values[si][pick(mu_values[si].size())];
    const bool braked = unit(rng) < o.braked_sample_share;
    const int wheel = c->brakeable_wheels[pick(c->brakeable_wheels.size())];
    const double slip = -config.slip.max_brake_slip * unit(rng);
    const Scenario& s = scenarios[si];
    const VehicleParamsd& n = s.vehicle;
    ++c->report->sample_states;
    if (braked) ++c->report->sampled_braked;
    const size_t n_corners = list.own_plant ? 1 : list.corners.size();
    for (size_t ci = 0; ci < n_corners; ++ci) {
      const VehicleParamsd plant = CornerPlant(s, list, ci);
      const double offset = list.own_plant ? 0.0 : list.corners[ci].friction_offset;
      const double mu = std::max(0.05, mu0 + offset);
      const double r = r_fraction * mu * plant.gravity_mps2 / vx;
      Inputd u;
      u.delta_rw_rad = steer;
      for (int i = 0; i < kNumWheels; ++i) {
        u.drive_torque_Nm[i] = s.drive_torque_Nm;
        u.mu[i] = mu;
      }
      Stated x, xd;
      VehicleOutputs<double> out;
      QuasiSteadyState(plant, vx, beta, r, u, braked ? wheel : -1, slip, &x, &xd, &out);
      double beta_true = 0.0, beta_dot = 0.0;
      BetaAndRate(x, xd, &beta_true, &beta_dot);
      const double vx_c = std::max(vx, n.min_speed_mps);
      // An estimated belief is taken as converged on the sampled state's friction.
      const double mu_c =
          config.friction.source == FrictionSource::kFixed ? config.friction.fixed_mu : mu;
      UpperInputs in;
      in.beta_dot_radps = beta_dot;
      in.yaw_accel_radps2 = xd[kR];
      in.vx_true_mps = vx;
      in.u1_N = 0.0;
      SlipEstimate view;
      view.nominal = &n;
      view.vx_mps = vx;
      view.yaw_rate_radps = r;
      view.ax_mps2 = out.ax_mps2;
      view.ay_mps2 = out.ay_mps2;
      view.omega_radps = braked ? x[kOmega + wheel] : 0.0;
      view.beta_rad = beta_true;
      view.delta_front_rad = steer;
      view.mu = mu_c;
      view.lambda_d_dot_per_s = 0.0;
      std::array<double, kNumWheels> braked_wheels{};
      if (braked) braked_wheels[wheel] = 1.0;
      in.u2_Nm = NominalBrakeYawMoment(view, nullptr, &x, braked_wheels);
      in.fhat = NominalBicycleForces(n, beta_true, r, vx_c, steer, out.ax_mps2, mu_c);
      in.vx_controller_mps = vx_c;
      in.zeta1_radps = 0.0;
      in.zeta2_radps2 = 0.0;
      const UpperResult ur = EvaluateUpper(n, plant, config, o.margin, in);
      const std::string corner = list.own_plant ? "scenario_plant" : list.corners[ci].name;
      VerifyPoint base =
          MakePoint("sample", s.name, corner, vx, beta_true, beta_true, r, steer, 0.0, mu);
      base.sample_index = k;
      const SnapshotSource snapshot{&x, &u,   &plant,      &n,   steer,   beta_true,
                                    r,  vx_c, out.ax_mps2, mu_c, in.u1_N, in.u2_Nm};
      AddUpperPoint(c, base, ur, false, snapshot);
      if (!braked) continue;
      const SlipTruth truth{&plant, &x, &xd, &out, s.drive_torque_Nm, 0.0};
      const SlipResult sr = EvaluateSlip(wheel, truth, view, o.margin);
      if (sr.valid) AddSlipPoint(c, base, wheel, sr, std::nan(""), false);
    }
  }
}

// A trajectory state shortly after a time step of the road's friction says so: the controller's
// belief jumps, the plant's lagged tire forces do not.
void AnnotateFrictionStep(const std::vector<Scenario>& scenarios, VerifyPoint* p) {
  if (!p->valid || p->source != "trajectory") return;
  for (const Scenario& s : scenarios) {
    const FrictionMap& f = s.friction;
    if (s.name != p->scenario || f.kind != FrictionMap::Kind::kTimeStep) continue;
    const double since = p->t_s - f.switch_time_s;
    if (since >= 0.0 && since < 0.2) {
      p->note = fmt::format("{:.3f} s after the road's friction step {:g} -> {:g} (+ offset)",
                            since, f.mu, f.mu_after);
    }
  }
}

void CheckOptions(const VerifyOptions& o) {
  const auto fail = [](const std::string& what) { throw InputError("verify: " + what); };
  const OperatingEnvelope& e = o.envelope;
  if (o.samples < 0) fail("the sample count must be >= 0");
  if (!(o.margin >= 0.0 && o.margin < 0.5)) fail("the margin must lie in [0, 0.5)");
  if (!(o.braked_sample_share >= 0.0 && o.braked_sample_share <= 1.0)) {
    fail("the braked share of the samples must lie in [0, 1]");
  }
  if (!(e.min_speed_mps > 0.0 && e.max_speed_mps >= e.min_speed_mps)) {
    fail("the envelope's speeds must satisfy 0 < min <= max");
  }
  if (!(e.max_beta_rad >= 0.0 && e.max_beta_rad < 1.5 && e.yaw_rate_fraction >= 0.0 &&
        e.max_steer_rad >= 0.0 && e.max_steer_rad < 1.0)) {
    fail("the envelope's sideslip, yaw-rate and steer ranges must be >= 0 (and small angles)");
  }
}

}  // namespace

VerifyReport VerifyGains(const ControllerSpec& spec, const std::vector<Scenario>& scenarios,
                         const UncertaintySet& uncertainty, const VerifyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (spec.type != "msmc") {
    throw InputError("verify: the gain bounds are those of the MSMC (eqs. 36-44, 53-62); '" +
                     spec.name + "' is of type '" + spec.type + "'");
  }
  if (scenarios.empty()) throw InputError("verify: no scenarios");
  CheckOptions(options);
  const MsmcConfig& m = spec.msmc;

  VerifyReport report;
  report.controller_name = spec.name;
  report.controller_file = spec.file;
  report.coordination = CoordinationModeName(m.mode);
  report.gain_placement = GainPlacementName(m.gain_placement);
  report.fhat_beta = options.fhat_beta == FhatBeta::kTruth ? "truth (verify option)"
                     : m.use_true_beta                     ? "truth (the controller's)"
                                                           : "observer (the controller's)";
  report.uncertainty_name = uncertainty.name;
  report.options = options;
  for (const Scenario& s : scenarios) report.scenarios.push_back(s.name);
  CornerList list;
  list.corners = uncertainty.corners;
  list.own_plant = list.corners.empty();
  if (list.own_plant) {
    report.corners.push_back("scenario_plant");
  } else {
    for (const UncertaintyCorner& c : list.corners) report.corners.push_back(c.name);
  }

  const struct {
    const char* name;
    const char* path;
    const char* unit;
    double k, phi;
  } surfaces[3] = {
      {"S1 sideslip", "upper_layer.k1_radps", "rad/s", m.k1_radps, m.phi1_rad},
      {"S2 yaw rate", "upper_layer.k2_radps2", "rad/s^2", m.k2_radps2, m.phi2_radps},
      {"S3 wheel slip", "slip_controller.k3_per_s", "1/s", m.slip.k3_per_s, m.slip.phi3},
  };
  Context context;
  context.spec = &spec;
  context.options = &options;
  context.report = &report;
  for (int j = 0; j < 3; ++j) {
    SurfaceBound& s = report.surfaces[j];
    s.name = surfaces[j].name;
    s.gain_path = surfaces[j].path;
    s.unit = surfaces[j].unit;
    s.k_configured = surfaces[j].k;
    s.phi = surfaces[j].phi;
    s.eta = options.margin * s.k_configured;
    context.acc[j].s = &s;
  }
  context.brakeable_wheels =
      m.slip.front_share_oversteer > 0.0 || m.slip.front_share_understeer > 0.0
          ? std::vector<int>{kFl, kFr, kRl, kRr}
          : std::vector<int>{kRl, kRr};

  if (options.trajectories) {
    for (const Scenario& scenario : scenarios) {
      const size_t n_corners = list.own_plant ? 1 : list.corners.size();
      for (size_t ci = 0; ci < n_corners; ++ci) {
        const Scenario sc = list.own_plant ? scenario : ApplyCorner(scenario, list.corners[ci]);
        VerifyRun run;
        run.scenario = scenario.name;
        run.corner = report.corners[ci];
        StateTap tap(sc);
        Probe probe(MakeController(spec), sc, &tap, &context, &run);
        SimulationOptions so;
        so.record_trace = false;
        so.driver = &tap;
        so.actuator_limits = spec.limits;
        const SimulationResult result = Simulate(sc, &probe, so);
        run.status = RunStatusName(result.status);
        run.end_time_s = result.end_time_s;
        report.trajectory_points += run.points;
        report.trajectory_outside += run.outside_envelope;
        report.runs.push_back(run);
      }
    }
  }
  EvaluateSamples(&context, scenarios, list);

  // Separate maxima (Assumption 4) and the verdicts.
  const double z1 = report.surfaces[kS1].z, z2 = report.surfaces[kS2].z;
  const auto& d = report.delta_max;
  const double box_num[3] = {
      report.surfaces[kS1].l_f + d[0][0] * z1 + d[0][1] * z2 + context.acc[kS1].off_diagonal_max,
      report.surfaces[kS2].l_f + d[1][0] * z1 + d[1][1] * z2 + context.acc[kS2].off_diagonal_max,
      report.surfaces[kS3].l_f + report.delta3_max * report.surfaces[kS3].z};
  const double box_d[3] = {d[0][0], d[1][1], report.delta3_max};
  report.pass = true;
  for (int j = 0; j < 3; ++j) {
    SurfaceBound& s = report.surfaces[j];
    s.k_min_box = SafeRatio(box_num[j], 1.0 - box_d[j] - options.margin);
    s.margin_abs = s.k_configured - s.k_min;
    s.margin_ratio = s.k_min > 0.0 ? s.k_configured / s.k_min - 1.0 : kInf;
    s.pass = s.points > 0 && std::isfinite(s.k_min) && s.k_configured >= s.k_min;
    s.band = s.pass && s.k_configured > 0.0 ? s.phi * std::atanh(s.k_min / s.k_configured) : kInf;
    report.pass = report.pass && s.pass;
  }
  if (report.dyc_points > 0) {
    report.dyc_gap_rms_radps2 = std::sqrt(report.dyc_gap_rms_radps2 / report.dyc_points);
  }
  for (int j = 0; j < 2; ++j) {
    SplitModelError(context.acc[j].k_min_snapshot, j, &report.surfaces[j].k_min_at);
    SplitModelError(context.acc[j].l_f_snapshot, j, &report.surfaces[j].l_f_at);
  }
  for (SurfaceBound& s : report.surfaces) {
    for (VerifyPoint* p : {&s.k_min_at, &s.l_f_at, &s.d_at, &s.z_at}) {
      AnnotateFrictionStep(scenarios, p);
    }
  }
  report.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::function<std::vector<std::pair<std::string, double>>(const ControllerSpec&)>
GainBoundsFunction(std::vector<Scenario> scenarios, UncertaintySet uncertainty,
                   VerifyOptions options) {
  return [scenarios = std::move(scenarios), uncertainty = std::move(uncertainty),
          options](const ControllerSpec& spec) {
    return GainBounds(VerifyGains(spec, scenarios, uncertainty, options));
  };
}

std::vector<std::pair<std::string, double>> GainBounds(const VerifyReport& report) {
  std::vector<std::pair<std::string, double>> out;
  for (const SurfaceBound& s : report.surfaces) out.emplace_back(s.gain_path, s.k_min);
  return out;
}

}  // namespace yawlab
