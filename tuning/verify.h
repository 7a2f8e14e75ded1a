// The sliding-condition gain bounds of the MSMC (TUNING.md section 3): `yawlab verify`.
//
// Upper layer (paper eqs. 30, 35-44). With y = [beta, r] and U = [Delta_y_c, M_z],
//   y_dot = f(x) + G(x) U,   G = [1/(m vx), 0; a/Izz, 1/Izz]                        (30, 35)
//   U     = G_hat^-1 (zeta_d - f_hat - K tanh(S/phi))                                (36, 49)
// and G = (I + Delta) G_hat give, exactly (eq. 41 with tanh for sign),
//   S_dot = (f - f_hat) + Delta (zeta_d - f_hat) - (I + Delta) K_eff tanh(S/phi),
// with K_eff = diag(K1, K2) for gain_placement "inside" (the eq. 36 form the proof uses, K1 in
// rad/s, K2 in rad/s^2) and K_eff = [K1, 0; a m_hat vx_hat/Izz_hat K1, K2] for "outside" (eq. 49
// as printed). Where |tanh| = 1 (outside the boundary layer) the reaching condition
// S_j S_dot_j <= -eta_j |S_j| (eq. 43) holds at the state x when
//   P_jj >= |f_j - f_hat_j| + sum_k |Delta_jk| |zeta_dk - f_hat_k| + sum_{k != j} |P_jk| + eta_j,
// P = (I + Delta) K_eff. With eta_j = margin * K_j this reads K_j >= k_j(x), and
// K_min_j = sup_x k_j(x); for "inside" (Delta_12 = 0)
//   k_j(x) = (|f_j - f_hat_j| + |Delta_jj| |zeta_dj - f_hat_j| + |P_jk|) / (1 + Delta_jj - margin):
// the condition after eq. 44, K_jj > L_fj + D_jj |zeta_dj - f_hat_j| + eta_j, state by state and
// without dropping eq. 44's factor (1 + Delta_jj) (< 1 for a heavier plant). The coupling |P_jk|
// uses the other surface's configured gain (zero unless the CG moves or the gains sit outside).
// Also reported: the separate maxima L_fj = sup |f_j - f_hat_j|, D_jk = sup |Delta_jk|,
// Z_j = sup |zeta_dj - f_hat_j| and the bound they imply (Assumption 4),
//   (L_fj + sum_k D_jk Z_k + sup sum_{k != j} |P_jk|) / (1 - D_jj - margin) >= K_min_j.
//
// What f, f_hat, G and Delta are here [decision]:
// - f (true): y_dot of the TRUE plant (model/dynamics.h, the 8-DOF model with the corner's
//   parameters) at the state x with the inputs actually applied, minus G_true U_applied,
//     f = [beta_dot - U1/(m vx); r_dot - (a U1 + U2)/Izz],
//   beta = atan2(vy, vx) and beta_dot as the simulator's truth; G_true is eq. 30 with the corner's
//   m, Izz, a and the true vx. U_applied is the applied actuator state (after the actuators'
//   range and rate limits) mapped through the controller's own actuator models:
//     U1 = 2 C_alpha_hat ddelta_applied, its AFS conversion inverted;
//     U2 = T/2 sum(+-F_t_hat,i cos(delta_i)) over the braked wheels (eq. 27), F_t_hat the slip
//          controller's nominal Dugoff force at the wheel's measured slip.
//   What the real tires make of the angle and the slips, against these, is model error (in f):
//   no loop corrects it. The gap between commanded and applied (saturation, rate limits, the slip
//   loop's transient) is not: no gain condition covers saturation, and the slip transient is S3's
//   (its size is reported apart).
//   So y_dot = f + G_true U_applied holds exactly, and f - f_hat holds everything the nominal
//   model misses: Dugoff vs the parabola of eq. 28, tire lag (eq. 19), load transfer, roll steer
//   and the roll coupling of the lateral equation, combined slip, the AFS and the brakes beyond
//   their nominal force and moment, the controller's estimation error. At the reported worst
//   cases this error is split into those parts (VerifyPoint).
// - f_hat: nominal_model.h (eqs. 28-29, nominal vehicle) at the controller's own inputs: its beta
//   (the observer's, or the truth when the controller's beta_source is "truth", or the truth
//   when VerifyOptions::fhat_beta is kTruth), its yaw rate (the measurement after its optional
//   pre-filter), max(vx_measured, v_min), the driver's road-wheel angle, the measured ax, its
//   friction belief.
// - zeta_d: the controller's reference derivatives [beta_d_dot, r_d_dot] (0 for the sideslip row
//   in bounded_beta, where S1 is a dead zone), from a shadow copy of its reference model.
// - Delta = G_true G_hat^-1 - I, in closed form
//     Delta = [m_hat vx_hat/(m vx) - 1, 0; (a - a_hat) m_hat vx_hat/Izz, Izz_hat/Izz - 1],
//   exactly 0 on a corner with the nominal mass, inertia and CG (and an exact speed).
//
// Lower layer (eqs. 53-62). With braking slip lambda = R_w omega/v - 1 (driving 1 - v/(R_w omega))
//   lambda_dot = a3(x) + b3(x) T_b,   b3 = -R_w/(I_w v) when braking,
// the slip law T_b = b3_hat^-1 (lambda_d_dot - K3 tanh(S3/phi3) - a3_hat) (eq. 61, as in
// slip_controller.h) gives S3_dot = (a3 - a3_hat) + Delta3 (lambda_d_dot - a3_hat)
// - (1 + Delta3) K3 tanh(S3/phi3), Delta3 = b3/b3_hat - 1, hence K3 >= F + eta3 (eq. 62) with
//   k3(x) = (|a3 - a3_hat| + |Delta3| |lambda_d_dot - a3_hat|) / (1 + Delta3 - margin).
// a3 from the true plant (true I_w, R_w, F_t, load and mu, the wheel-centre speed v = |v_xw| and
// its true derivative, the drive torque); a3_hat = -R_w^2 F_t_hat/(I_w v_hat)
// - (1 + lambda_hat) a_x/v_hat, the slip controller's own model (nominal Dugoff F_t_hat at its
// slip, slip angle, load and mu; v_dot taken as the measured ax; T_drive taken as 0). On the
// braked wheels only; lambda_d_dot recovered exactly from the controller's filtered targets.
//
// Where: along the closed-loop runs of every scenario on every corner of the uncertainty set,
// at every controller sample, with the run's exact plant state (read through the simulator's
// Driver hook; the hook replays the scenario's steering at each step start, so the steering is
// held over each plant step, which the plain simulator evaluates at RK4's stage times), within
// the operating envelope (vx >= min speed, |beta| <= max beta); plus seeded random states of the
// envelope, each on every corner: vx, beta, r (a fraction of mu g/vx), the driver's road-wheel
// angle and mu (the scenarios' friction values with the corner's offset) drawn uniformly, no AFS,
// and in a share of them one brakeable wheel at a braking slip in [-max_brake_slip, 0]. The rest
// of a sampled state is quasi-steady: lateral forces at their steady state, load-transfer
// filters at the current accelerations, roll at its equilibrium, no roll rate; zeta_d = 0 and
// lambda_d_dot = 0 there (a steady reference).
//
// Honesty: every maximum is an estimate of a supremum from finitely many states, not a bound; a
// state not visited can be worse. With the boundary layer the guarantee, where it holds, is
// convergence to the band |S_j| <= phi_j atanh(K_min_j/K_j) (about phi_j), not to S = 0; where an
// actuator saturates or the allocation does not realise eq. 36, the law is not the one analysed.
// K_min depends on the configured gains only through the closed-loop trajectories (and the
// coupling term), so `yawlab tune` can use K >= K_min (GainBounds) as a constraint.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "control/io/controller_io.h"
#include "model/scenario.h"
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
