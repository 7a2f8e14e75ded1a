#include "tuning/fit_quality.h"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>

#include "tuning/fit_internal.h"

namespace yawlab {

using namespace fit_internal;  // NOLINT: the fit's shared helpers

namespace {

constexpr double kDeterminedRelativeStd = 0.10;  // "determined": relative std dev at most this
constexpr double kDirectionWeight = 0.1;         // a parameter "in" a direction above this share

// "0.71 a - 0.70 b": a unit eigenvector over the parameter names.
std::string Combination(const Eigen::VectorXd& v, const std::vector<FitParameterReport>& params) {
  std::string out;
  for (int j = 0; j < v.size(); ++j) {
    if (v(j) * v(j) < kDirectionWeight * 0.5) continue;
    out += (out.empty() ? (v(j) < 0 ? "-" : "") : (v(j) < 0 ? " - " : " + ")) +
           Format(std::abs(v(j)), 2) + " " + params[j].name;
  }
  return out;
}

}  // namespace

void EvaluateQualityGate(const FitOptions& options, FitResult* r) {
  r->gate_failures.clear();
  r->determined.clear();
  r->undetermined.clear();
  r->weak_directions.clear();
  if (!r->solved) {  // a validation: nothing fitted, nothing to gate
    r->gate_passed = true;
    return;
  }
  for (const FitChannelReport& c : r->channels) {
    const std::string where = FileStem(r->trace_files[c.trace]) + " " + FitChannelColumn(c.channel);
    if (!std::isfinite(c.after.r2)) {
      r->gate_failures.push_back(where +
                                 ": no R^2 after the fit (the fitted simulation diverged "
                                 "or the channel is constant)");
    } else if (c.after.r2 < options.min_r2) {
      r->gate_failures.push_back(where + ": R^2 after the fit " + Format(c.after.r2, 4) +
                                 " < --min-r2 " + Format(options.min_r2, 4) +
                                 ": the fitted model does not reproduce this channel");
    }
  }
  const int n = static_cast<int>(r->parameters.size());
  std::vector<std::string> why(n);  // per parameter: why it is not determined ("" = determined)
  for (int j = 0; j < n; ++j) {
    const FitParameterReport& p = r->parameters[j];
    if (p.at_bound) {
      r->gate_failures.push_back(p.name + " = " + Format(p.estimate) + " sits at its bound [" +
                                 Format(p.lower) + ", " + Format(p.upper) +
                                 "]: the data push it further (a wrong model, start or unit?)");
      why[j] = "at its bound";
    } else if (!std::isfinite(p.std_dev)) {
      why[j] = "in the Jacobian's null space (rank-deficient)";
    }
  }
  std::vector<std::string> null_names;
  for (int j = 0; j < n; ++j) {
    if (why[j].rfind("in the Jacobian", 0) == 0) null_names.push_back(r->parameters[j].name);
  }
  if (!null_names.empty() || r->rank_deficient) {
    r->gate_failures.push_back("unidentifiable: the Jacobian is rank-deficient" +
                               (null_names.empty()
                                    ? std::string(" (some combination of the free parameters)")
                                    : "; the data do not determine " + JoinNames(null_names)));
  }
  // The relative covariance of the parameters with a standard deviation.
  std::vector<int> idx;
  for (int j = 0; j < n; ++j) {
    if (std::isfinite(r->parameters[j].std_dev) && r->parameters[j].estimate != 0) idx.push_back(j);
  }
  const int m = static_cast<int>(idx.size());
  if (m > 0 && static_cast<int>(r->correlation.size()) == n) {
    Eigen::MatrixXd c(m, m);
    for (int a = 0; a < m; ++a) {
      for (int b = 0; b < m; ++b) {
        const FitParameterReport& pa = r->parameters[idx[a]];
        const FitParameterReport& pb = r->parameters[idx[b]];
        const double corr = a == b ? 1.0 : r->correlation[idx[a]][idx[b]];
        c(a, b) = (std::isfinite(corr) ? corr : 0.0) * (pa.std_dev / std::abs(pa.estimate)) *
                  (pb.std_dev / std::abs(pb.estimate));
      }
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(c);
    for (int k = m - 1; k >= 0; --k) {  // largest first
      const double rel_std = std::sqrt(std::max(eigen.eigenvalues()(k), 0.0));
      if (!(rel_std > options.max_direction_relative_std)) continue;
      Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
      for (int a = 0; a < m; ++a) v(idx[a]) = eigen.eigenvectors()(a, k);
      if (v.maxCoeff() < -v.minCoeff()) v = -v;
      const std::string combination = Combination(v, r->parameters);
      r->weak_directions.push_back(combination + " (relative std dev " +
                                   Format(100.0 * rel_std, 3) + " %)");
      r->gate_failures.push_back("unidentifiable direction: the data do not determine " +
                                 combination + " (relative standard deviation " +
                                 Format(100.0 * rel_std, 3) + " % > " +
                                 Format(100.0 * options.max_direction_relative_std, 3) + " %)");
      for (int j = 0; j < n; ++j) {
        if (v(j) * v(j) > kDirectionWeight && why[j].empty()) {
          why[j] = "in the weak direction " + combination;
        }
      }
    }
  }
  for (int j = 0; j < n; ++j) {
    const FitParameterReport& p = r->parameters[j];
    if (why[j].empty() && p.std_dev > kDeterminedRelativeStd * std::abs(p.estimate)) {
      why[j] = "relative standard deviation " +
               Format(100.0 * p.std_dev / std::abs(p.estimate), 3) + " % > 10 %";
    }
    if (why[j].empty()) {
      r->determined.push_back(p.name);
    } else {
      r->undetermined.push_back(p.name + " (" + why[j] + ")");
    }
  }
  r->gate_passed = r->gate_failures.empty();
}

std::string QualityGateText(const FitResult& r, bool markdown) {
  if (!r.solved) return "";
  std::ostringstream s;
  const char* bullet = markdown ? "- " : "  ";
  s << (markdown ? "## Quality gate\n\n" : "")
    << "quality gate: " << (r.gate_passed ? "PASSED" : "FAILED (the fitted vehicle is not written)")
    << "\n";
  if (markdown) s << "\n";
  for (const std::string& f : r.gate_failures) s << bullet << f << "\n";
  if (markdown && !r.gate_failures.empty()) s << "\n";
  s << "the data determine: " << (r.determined.empty() ? "none" : JoinNames(r.determined)) << "\n";
  if (markdown) s << "\n";
  s << "the data do not determine: "
    << (r.undetermined.empty() ? "none" : JoinNames(r.undetermined)) << "\n";
  return s.str();
}

}  // namespace yawlab
