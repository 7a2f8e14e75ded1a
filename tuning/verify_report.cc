// The reports of `yawlab verify` (tuning/verify.h): the text the command prints and the JSON it
// writes, from a VerifyReport.
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "model/io/table.h"
#include "tuning/verify.h"

namespace yawlab {
namespace {

constexpr int kS3 = 2;  // the slip surface, the third of VerifyReport::surfaces
// ---------------------------------------------------------------------------------------------
// Text.
std::string Num(double v, int digits = 4) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "-";
  return fmt::format("{:.{}g}", v, digits);
}

std::string Fixed(double v, int decimals) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : Num(v);
}

std::string Percent(double part, double whole) {
  return whole > 0 ? Fixed(100.0 * part / whole, 1) + " %" : "-";
}

std::string DescribePoint(const VerifyPoint& p, bool slip) {
  if (!p.valid) return "no state evaluated";
  std::string s = p.source == "trajectory" ? "trajectory " + p.scenario + " @ " + p.corner +
                                                 ", t = " + Fixed(p.t_s, 3) + " s"
                                           : "sample #" + std::to_string(p.sample_index) + " (" +
                                                 p.scenario + "'s frictions) @ " + p.corner;
  s += ": vx " + Fixed(p.vx_mps, 2) + " m/s, beta " + Fixed(p.beta_rad, 4) + " rad";
  if (p.beta_fhat_rad != p.beta_rad) s += " (f_hat at " + Fixed(p.beta_fhat_rad, 4) + ")";
  s += ", r " + Fixed(p.yaw_rate_radps, 4) + " rad/s, delta " + Fixed(p.delta_driver_rad, 4) +
       " rad, afs " + Fixed(p.afs_rad, 4) + " rad, mu " + Fixed(p.mu, 2);
  if (slip) {
    s += ", wheel " + std::string(p.wheel >= 0 ? kWheelNames[p.wheel] : "?") + " lambda " +
         Fixed(p.slip_ratio, 4) + " (lambda_d " + Num(p.lambda_d) + ")";
  }
  s += "\n      " + std::string(slip ? "a3 - a3_hat" : "f - f_hat") + " = " + Num(p.model_error) +
       ", Delta = " + Num(p.delta) + ", " + (slip ? "lambda_d_dot - a3_hat" : "zeta_d - f_hat") +
       " = " + Num(p.zeta_minus_fhat) + ", needs K >= " + Num(p.requirement);
  if (std::isfinite(p.error_lag)) {
    s += "\n      f - f_hat = tire lag " + Num(p.error_lag) + " + AFS beyond its nominal force " +
         Num(p.error_afs) + " + brakes beyond their nominal moment " + Num(p.error_dyc) +
         " + beta estimation " + Num(p.error_estimation) +
         " + the rest (tire curves, parameters, loads, roll steer) " + Num(p.error_rest);
  }
  if (!p.note.empty()) s += "\n      (" + p.note + ")";
  return s;
}

nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json PointToJson(const VerifyPoint& p) {
  if (!p.valid) return nlohmann::json();
  nlohmann::json j;
  j["source"] = p.source;
  j["scenario"] = p.scenario;
  j["corner"] = p.corner;
  if (p.source == "trajectory") {
    j["t_s"] = p.t_s;
  } else {
    j["sample_index"] = p.sample_index;
  }
  j["vx_mps"] = p.vx_mps;
  j["beta_rad"] = p.beta_rad;
  j["beta_fhat_rad"] = Finite(p.beta_fhat_rad);
  j["yaw_rate_radps"] = p.yaw_rate_radps;
  j["delta_driver_rad"] = p.delta_driver_rad;
  j["afs_rad"] = p.afs_rad;
  j["mu"] = p.mu;
  if (p.wheel >= 0) {
    j["wheel"] = kWheelNames[p.wheel];
    j["slip_ratio"] = p.slip_ratio;
    j["lambda_d"] = Finite(p.lambda_d);
  }
  j["model_error"] = Finite(p.model_error);
  j["delta"] = Finite(p.delta);
  j["zeta_minus_fhat"] = Finite(p.zeta_minus_fhat);
  j["requirement"] = Finite(p.requirement);
  if (std::isfinite(p.error_lag)) {
    j["model_error_split"] = {{"tire_lag", p.error_lag},
                              {"afs_beyond_nominal", p.error_afs},
                              {"brakes_beyond_nominal", p.error_dyc},
                              {"beta_estimation", p.error_estimation},
                              {"rest", p.error_rest}};
  }
  if (!p.note.empty()) j["note"] = p.note;
  return j;
}

}  // namespace

std::string VerifyReportText(const VerifyReport& r) {
  const VerifyOptions& o = r.options;
  std::string t;
  t += "yawlab verify: " + r.controller_name +
       (r.controller_file.empty() ? "" : " (" + r.controller_file + ")") + ", coordination " +
       r.coordination + ", gain placement " + r.gain_placement +
       (r.gain_placement == "inside" ? " (eq. 36)" : " (eq. 49 as printed)") + "\n";
  t += "f_hat: the nominal model of eqs. 28-29 at the controller's inputs, beta = " + r.fhat_beta +
       "; eta_j = " + Num(o.margin) + " * K_j\n";
  t += "scenarios:";
  for (const std::string& s : r.scenarios) t += " " + s;
  t += "; uncertainty set " + r.uncertainty_name + ": " + std::to_string(r.corners.size()) +
       " corner(s)\n";
  if (!r.runs.empty()) {
    std::string unusual;
    for (const VerifyRun& run : r.runs) {
      if (run.status != std::string("completed")) {
        unusual += std::string(unusual.empty() ? " " : ", ") + run.scenario + "@" + run.corner +
                   " " + run.status + " at " + Fixed(run.end_time_s, 2) + " s";
      }
    }
    t += "closed loop: " + std::to_string(r.runs.size()) + " runs" +
         (unusual.empty() ? ", all completed" : ", not completed:" + unusual) + "\n";
    std::string left;
    for (const VerifyRun& run : r.runs) {
      if (run.outside_envelope == 0) continue;
      left += "\n    " + run.scenario + "@" + run.corner +
              " from t = " + Fixed(run.left_envelope_t_s, 3) + " s (peak |beta| " +
              Fixed(run.peak_beta_rad, 3) + " rad)";
    }
    if (!left.empty()) {
      t += "  runs that left the envelope (the conditions say nothing about what follows):" + left +
           "\n";
    }
    t += "  " + std::to_string(r.trajectory_points) +
         " controller samples in the envelope (vx >= " + Num(o.envelope.min_speed_mps) +
         " m/s, |beta| <= " + Num(o.envelope.max_beta_rad) + " rad); " +
         std::to_string(r.trajectory_outside) + " outside it, not counted\n";
  } else {
    t += "closed loop: not evaluated\n";
  }
  t += "samples: " + std::to_string(r.sample_states) + " states x " +
       std::to_string(r.corners.size()) + " corner(s) (seed " + std::to_string(o.seed) + "; vx " +
       Num(o.envelope.min_speed_mps) + ".." + Num(o.envelope.max_speed_mps) +
       " m/s, |beta| <= " + Num(o.envelope.max_beta_rad) +
       " rad, |r| <= " + Num(o.envelope.yaw_rate_fraction) +
       "*mu*g/vx, |delta| <= " + Num(o.envelope.max_steer_rad) +
       " rad, mu from the scenarios' roads with each corner's "
       "offset; quasi-steady), " +
       std::to_string(r.sampled_braked) + " with a braked wheel\n\n";

  Table surfaces({{"surface", Align::kLeft, 14, 0},
                  {"gain", Align::kLeft, 26},
                  {"K", Align::kRight, 10},
                  {"K_min", Align::kRight, 10},
                  {"K/K_min-1", Align::kRight, 11},
                  {"K-K_min", Align::kRight, 11},
                  {"verdict", Align::kLeft, 0, 2}});
  for (const SurfaceBound& s : r.surfaces) {
    surfaces.Row({s.name, s.gain_path, Num(s.k_configured), Num(s.k_min),
                  std::isfinite(s.margin_ratio) ? Fixed(100.0 * s.margin_ratio, 1) + " %"
                                                : Num(s.margin_ratio),
                  Num(s.margin_abs),
                  s.points == 0 ? "FAIL (no states)"
                  : s.pass      ? "PASS"
                                : "FAIL"});
  }
  t += surfaces.Text();
  t += "(K in rad/s, rad/s^2, 1/s. K_min = sup over the states of the gain each needs, "
       "(|f_j - f_hat_j| + |Delta_jj| |zeta_dj - f_hat_j| + coupling) / (1 + Delta_jj - margin))\n";

  for (int j = 0; j < 3; ++j) {
    const SurfaceBound& s = r.surfaces[j];
    const bool slip = j == kS3;
    t += "\n" + s.name + " [" + s.unit + "]: " + (slip ? "L_f3 = sup|a3 - a3_hat| = " : "L_f = ") +
         Num(s.l_f) + " (trajectories " + Num(s.l_f_trajectories) + ", samples " +
         Num(s.l_f_samples) + "), D = " + Num(s.d) +
         (s.d > 0.0 && s.d_at.valid ? " (" + s.d_at.scenario + " @ " + s.d_at.corner + ")" : "") +
         ", sup|" + (slip ? "lambda_d_dot - a3_hat" : "zeta_d - f_hat") + "| = " + Num(s.z) + "\n";
    t += "  K_min " + Num(s.k_min) + " (trajectories " + Num(s.k_min_trajectories) + ", samples " +
         Num(s.k_min_samples) + "); without eta " + Num(s.k_min_no_eta) +
         (slip ? " (= F of eq. 62)" : "") + "; from the separate maxima " + Num(s.k_min_box) + "\n";
    t += "  the configured K is short of what the state needs at " +
         std::to_string(s.violated_points) + " of " + std::to_string(s.points) + " states (" +
         Percent(s.violated_points, s.points) + ")\n";
    t += "  worst case (K_min): " + DescribePoint(s.k_min_at, slip) + "\n";
    if (s.l_f_at.valid &&
        !(s.l_f_at.source == s.k_min_at.source && s.l_f_at.t_s == s.k_min_at.t_s &&
          s.l_f_at.sample_index == s.k_min_at.sample_index &&
          s.l_f_at.corner == s.k_min_at.corner && s.l_f_at.scenario == s.k_min_at.scenario)) {
      t += "  L_f attained at: " + DescribePoint(s.l_f_at, slip) + "\n";
    }
  }
  const auto& d = r.delta_max;
  t += "\nDelta = G G_hat^-1 - I, sup|Delta_jk| = [" + Num(d[0][0]) + ", " + Num(d[0][1]) + "; " +
       Num(d[1][0]) + ", " + Num(d[1][1]) + "]; slip surface sup|Delta3| = " + Num(r.delta3_max) +
       "\n";
  if (r.trajectory_points > 0) {
    t += "applied law: an actuator at a range or rate limit at " +
         Percent(r.saturated_points, r.trajectory_points) +
         " of the trajectory states (a slip target at the cap included); the upper layer's command "
         "met the eq. 36 target G_hat U = zeta_d - f_hat - K tanh(S/phi) within 5 % at " +
         Percent(r.law_realised_points, r.trajectory_points) + " of them" +
         (r.coordination == "bounded_beta"
              ? " (bounded_beta's allocation trades it against actuator effort and drops the "
                "sideslip row inside the bound)"
              : "") +
         ". Where the applied law is not eq. 36, these conditions do not apply.\n";
  }
  if (r.dyc_points > 0) {
    t += "DYC: the lower layer's gap |M_z applied - M_z commanded|/Izz_hat (the brakes' moment by "
         "the controller's own tire model at the wheels' slips; slip transients, the slip cap and "
         "brake rate limits, S3's and saturation's business, not in L_f2) max " +
         Num(r.dyc_gap_max_radps2) + " rad/s^2, rms " + Num(r.dyc_gap_rms_radps2) +
         " rad/s^2 over " + std::to_string(r.dyc_points) + " states with a command\n";
  }
  t += "\nRead with care:\n";
  t += "- K_min, L_f and D are maxima over " + std::to_string(r.trajectory_points) +
       " trajectory states and " + std::to_string(r.sample_states * r.corners.size()) +
       " sampled states: estimates of a supremum, not bounds. A state not visited can need more; "
       "the worst cases found are shown above.\n";
  t += "- tanh(S/phi) replaces sign(S): where K_j > K_min_j the reaching condition holds only "
       "outside the band |S_j| <= phi_j*atanh(K_min_j/K_j), so the guarantee is convergence to a "
       "band of width ~phi, not to S = 0.";
  std::string bands;
  for (const SurfaceBound& s : r.surfaces) {
    if (s.pass) bands += " " + s.name + " |S| <= " + Num(s.band, 3) + ";";
  }
  t += bands.empty() ? " (no surface passes)\n" : " Bands:" + bands + "\n";
  std::string failed;
  for (const SurfaceBound& s : r.surfaces) {
    if (!s.pass) failed += (failed.empty() ? "" : ", ") + s.name.substr(0, 2);
  }
  t += "\nverdict: " + std::string(r.pass ? "PASS" : "FAIL (" + failed + ")") + "   [" +
       Fixed(r.wall_time_s, 2) + " s]\n";
  if (r.pass) {
    t += "PASS says the configured gains exceed the estimated K_min, no more: it does not promise "
         "that the closed loop slides where actuators saturate or the law is not eq. 36" +
         std::string(r.trajectory_outside > 0
                         ? ", nor that it stays in the envelope (some runs left it, see above)"
                         : "") +
         ".\n";
  }
  return t;
}

nlohmann::json VerifyReportToJson(const VerifyReport& r) {
  nlohmann::json j;
  j["controller"] = r.controller_name;
  j["controller_file"] = r.controller_file;
  j["coordination"] = r.coordination;
  j["gain_placement"] = r.gain_placement;
  j["fhat_beta"] = r.fhat_beta;
  j["uncertainty"] = r.uncertainty_name;
  j["scenarios"] = r.scenarios;
  j["corners"] = r.corners;
  const VerifyOptions& o = r.options;
  j["options"] = {{"samples", o.samples},
                  {"seed", o.seed},
                  {"margin", o.margin},
                  {"trajectories", o.trajectories},
                  {"braked_sample_share", o.braked_sample_share},
                  {"envelope",
                   {{"min_speed_mps", o.envelope.min_speed_mps},
                    {"max_speed_mps", o.envelope.max_speed_mps},
                    {"max_beta_rad", o.envelope.max_beta_rad},
                    {"yaw_rate_fraction", o.envelope.yaw_rate_fraction},
                    {"max_steer_rad", o.envelope.max_steer_rad}}}};
  nlohmann::json surfaces = nlohmann::json::array();
  for (const SurfaceBound& s : r.surfaces) {
    surfaces.push_back({{"name", s.name},
                        {"gain_path", s.gain_path},
                        {"unit", s.unit},
                        {"k_configured", s.k_configured},
                        {"phi", s.phi},
                        {"eta", s.eta},
                        {"k_min", Finite(s.k_min)},
                        {"k_min_no_eta", Finite(s.k_min_no_eta)},
                        {"k_min_trajectories", Finite(s.k_min_trajectories)},
                        {"k_min_samples", Finite(s.k_min_samples)},
                        {"k_min_box", Finite(s.k_min_box)},
                        {"l_f", Finite(s.l_f)},
                        {"l_f_trajectories", Finite(s.l_f_trajectories)},
                        {"l_f_samples", Finite(s.l_f_samples)},
                        {"d", Finite(s.d)},
                        {"z", Finite(s.z)},
                        {"margin_ratio", Finite(s.margin_ratio)},
                        {"margin_abs", Finite(s.margin_abs)},
                        {"band", Finite(s.band)},
                        {"pass", s.pass},
                        {"points", s.points},
                        {"violated_points", s.violated_points},
                        {"k_min_at", PointToJson(s.k_min_at)},
                        {"l_f_at", PointToJson(s.l_f_at)},
                        {"d_at", PointToJson(s.d_at)},
                        {"z_at", PointToJson(s.z_at)}});
  }
  j["surfaces"] = surfaces;
  j["delta_max"] = {{r.delta_max[0][0], r.delta_max[0][1]}, {r.delta_max[1][0], r.delta_max[1][1]}};
  j["delta3_max"] = r.delta3_max;
  nlohmann::json runs = nlohmann::json::array();
  for (const VerifyRun& run : r.runs) {
    runs.push_back({{"scenario", run.scenario},
                    {"corner", run.corner},
                    {"status", run.status},
                    {"end_time_s", run.end_time_s},
                    {"peak_beta_rad", run.peak_beta_rad},
                    {"points", run.points},
                    {"outside_envelope", run.outside_envelope},
                    {"left_envelope_t_s", Finite(run.left_envelope_t_s)}});
  }
  j["runs"] = runs;
  j["trajectory_points"] = r.trajectory_points;
  j["trajectory_outside_envelope"] = r.trajectory_outside;
  j["sample_states"] = r.sample_states;
  j["sampled_states_evaluated"] = r.sample_states * static_cast<long>(r.corners.size());
  j["sampled_braked"] = r.sampled_braked;
  j["saturated_points"] = r.saturated_points;
  j["law_realised_points"] = r.law_realised_points;
  j["dyc_delivery"] = {{"points", r.dyc_points},
                       {"gap_max_radps2", r.dyc_gap_max_radps2},
                       {"gap_rms_radps2", r.dyc_gap_rms_radps2}};
  j["pass"] = r.pass;
  j["notes"] = {
      "K_min, L_f and D are maxima over the states evaluated: estimates of a supremum, not bounds",
      "with tanh(S/phi) the guarantee is convergence to the band |S_j| <= phi_j*atanh(K_min_j/K_j) "
      "(about phi), not to S = 0",
      "null stands for an infinite or undefined value"};
  return j;
}

}  // namespace yawlab
