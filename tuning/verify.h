// The sliding-condition gain bounds of the MSMC: `yawlab verify` (docs/verify.md).
//
// For each sliding surface (S1 sideslip, S2 yaw rate: paper eq. 44 in the eq. 36 form, keeping
// its factor (1 + Delta_jj); S3 wheel slip: eq. 62) it estimates K_min_j, the smallest gain for
// which the reaching condition holds, as the maximum over the visited states x of
//   k_j(x) = (|f_j - f_hat_j| + |Delta_jj| |zeta_dj - f_hat_j| + coupling) / (1 + Delta_jj -
//   margin)
// (S3: a3, a3_hat and Delta3 in place of f, f_hat and Delta), with f from the true 8-DOF plant of
// each uncertainty corner, f_hat from the controller's nominal model at its own estimates and
// Delta = G_true G_hat^-1 - I. The states are every controller sample of the closed-loop runs of
// every scenario on every corner, inside the operating envelope, plus seeded quasi-steady states
// of the envelope. Units: K1 rad/s, K2 rad/s^2, K3 1/s.
//
// The result is an estimate of a supremum from finitely many states, not a bound: a state not
// visited can need more. Where an actuator saturates or the allocation does not realise eq. 36
// the analysed law is not the applied one. The derivation, what exactly f, f_hat and Delta are
// and how to read the report: docs/verify.md, "What is computed".
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "control/io/controller_io.h"
#include "sim/scenario.h"
#include "tuning/uncertainty.h"

namespace yawlab {

enum class FhatBeta {
  kController,  // the beta the controller uses (its observer's, or the truth if so configured)
  kTruth,       // the plant's beta, whatever the controller uses (isolates the model error)
};

// The region the samples cover and the trajectory points are restricted to.
struct OperatingEnvelope {
  double min_speed_mps = 10.0;
  double max_speed_mps = 35.0;
  double max_beta_rad = 0.15;
  double yaw_rate_fraction = 1.0;  // |r| <= fraction * mu * g / vx
  double max_steer_rad = 0.1;      // driver's road-wheel angle
};

struct VerifyOptions {
  int samples = 2000;  // random envelope states, each evaluated on every corner
  unsigned seed = 1;
  double margin = 0.05;  // eta_j = margin * K_j
  FhatBeta fhat_beta = FhatBeta::kController;
  bool trajectories = true;          // the closed-loop runs (scenarios x corners)
  double braked_sample_share = 0.5;  // share of the samples with one braked wheel
  OperatingEnvelope envelope;
};

// Where a maximum was attained: the state and the quantities of its surface there.
struct VerifyPoint {
  bool valid = false;
  std::string source;  // "trajectory" or "sample"
  std::string scenario;
  std::string corner;
  int sample_index = -1;       // samples
  double t_s = 0.0;            // trajectories
  double vx_mps = 0.0;         // true
  double beta_rad = 0.0;       // true
  double beta_fhat_rad = 0.0;  // the beta f_hat was evaluated at
  double yaw_rate_radps = 0.0;
  double delta_driver_rad = 0.0;
  double afs_rad = 0.0;
  double mu = 0.0;  // true friction (front left)
  int wheel = -1;   // slip surface: the braked wheel (kFl..kRr)
  double slip_ratio = 0.0;
  double lambda_d = 0.0;
  double model_error = 0.0;      // f_j - f_hat_j (a3 - a3_hat for the slip surface)
  double delta = 0.0;            // Delta_jj
  double zeta_minus_fhat = 0.0;  // zeta_dj - f_hat_j (lambda_d_dot - a3_hat)
  double requirement = 0.0;      // k_j(x): the gain this state needs
  // Upper surfaces, at the reported worst cases: f_j - f_hat_j split exactly into the tire lag
  // (the plant's lagged F_s against their steady state, eq. 19), the AFS beyond its nominal force
  // (what the applied angle changes in the steady-state y_dot, minus G U1), the brakes beyond
  // their nominal moment (what the brake slips change, minus G U2), the estimation (f_hat at the
  // true beta minus f_hat at the beta used) and the rest (tire curves and parameters, loads, roll
  // and roll steer, kinematics). NaN where not evaluated.
  double error_lag = std::nan(""), error_afs = std::nan(""), error_dyc = std::nan(""),
         error_estimation = std::nan(""), error_rest = std::nan("");
  std::string note;  // e.g. how long after a friction step the state is
};

struct SurfaceBound {
  std::string name;       // "S1 sideslip", "S2 yaw rate", "S3 wheel slip"
  std::string gain_path;  // the controller file's key (NumericFields), e.g. "upper_layer.k1_radps"
  std::string unit;
  double k_configured = 0.0;
  double phi = 0.0;           // boundary layer
  double eta = 0.0;           // margin * K
  double k_min = 0.0;         // sup k_j(x), with eta (infinity if a state has 1 + Delta <= margin)
  double k_min_no_eta = 0.0;  // the same with eta = 0 (for S3 this is F of eq. 62)
  double k_min_trajectories = 0.0, k_min_samples = 0.0;
  double k_min_box = 0.0;  // from the separate maxima (see the header)
  double l_f = 0.0;        // sup |f_j - f_hat_j|
  double l_f_trajectories = 0.0, l_f_samples = 0.0;
  double d = 0.0;             // sup |Delta_jj|
  double z = 0.0;             // sup |zeta_dj - f_hat_j|
  double margin_ratio = 0.0;  // K/K_min - 1
  double margin_abs = 0.0;    // K - K_min
  double band = 0.0;          // phi atanh(K_min/K) when K > K_min, else infinity
  bool pass = false;
  long points = 0;           // states evaluated for this surface
  long violated_points = 0;  // states where k_j(x) > K (the configured gain is not enough)
  VerifyPoint k_min_at, l_f_at, d_at, z_at;
};

struct VerifyRun {
  std::string scenario;
  std::string corner;
  std::string status;  // RunStatusName
  double end_time_s = 0.0;
  double peak_beta_rad = 0.0;
  long points = 0;                          // controller samples in the envelope
  long outside_envelope = 0;                // controller samples not counted
  double left_envelope_t_s = std::nan("");  // the first of them
};

struct VerifyReport {
  std::string controller_name, controller_file;
  std::string coordination, gain_placement, fhat_beta;
  std::string uncertainty_name;
  std::vector<std::string> scenarios, corners;
  VerifyOptions options;
  std::array<SurfaceBound, 3> surfaces;              // S1, S2, S3
  std::array<std::array<double, 2>, 2> delta_max{};  // sup |Delta_jk| of the upper layer
  double delta3_max = 0.0;
  std::vector<VerifyRun> runs;
  long trajectory_points = 0, trajectory_outside = 0;
  long sample_states = 0, sampled_braked = 0;
  // Trajectory points with an actuator at a range or rate limit, or a slip target at the cap.
  long saturated_points = 0;
  long law_realised_points = 0;  // ... where G_hat U equals the eq. 36 target within 5 %
  // The lower layer's gap, not part of L_f2: |U2 applied - M_z commanded| / Izz_hat over the
  // trajectory states with a yaw-moment command (slip transients and brake rate limits).
  long dyc_points = 0;
  double dyc_gap_max_radps2 = 0.0, dyc_gap_rms_radps2 = 0.0;
  bool pass = false;
  double wall_time_s = 0.0;  // in the text report only: the JSON is the same bytes every run
};

// Evaluates the bounds for an MSMC spec on the scenarios x corners (an empty set of corners: each
// scenario's own plant). Throws InputError for a controller that is not an MSMC or bad options.
VerifyReport VerifyGains(const ControllerSpec& spec, const std::vector<Scenario>& scenarios,
                         const UncertaintySet& uncertainty, const VerifyOptions& options = {});

// (gain path, K_min) per surface, the form TuneOptions::gain_bounds takes.
std::vector<std::pair<std::string, double>> GainBounds(const VerifyReport& report);
// A TuneOptions::gain_bounds: VerifyGains on the given set for each candidate spec. VerifyGains
// keeps no shared state, so it may run on several threads at once. With options.trajectories
// false, K_min does not depend on the gains (bar the coupling term) and one call is enough.
std::function<std::vector<std::pair<std::string, double>>(const ControllerSpec&)>
GainBoundsFunction(std::vector<Scenario> scenarios, UncertaintySet uncertainty,
                   VerifyOptions options = {});

// The human-readable report (what `yawlab verify` prints) and the same numbers as JSON.
std::string VerifyReportText(const VerifyReport& report);
nlohmann::json VerifyReportToJson(const VerifyReport& report);

}  // namespace yawlab
