// The quality gate of `yawlab fit`: a fit whose result should not be trusted exits 1 and does not
// write the fitted vehicle (the report is still written, and says why). It fails when
// - any fitted channel's R^2 (free simulation of the whole trace with the fitted parameters) is
//   below FitOptions::min_r2 (default 0.8), or the fitted simulation diverged;
// - a parameter sits at a bound (the data push it further: the model or the start is wrong);
// - a direction of the free parameters is unidentifiable: the Jacobian is rank-deficient (the
//   covariance names the parameters in its null space), or, from ceres::Covariance of the
//   parameters (relative to their estimates, the initial states marginalised), an eigen-direction
//   has a relative standard deviation above FitOptions::max_direction_relative_std (default
//   0.5): the data cannot tell that combination of parameters within +-50 %. Its eigenvalues are
//   the inverse squares of the singular values of the parameter Jacobian once the initial states
//   are eliminated, so this is the Jacobian's SVD in the parameters' relative units.
// It also lists which parameters the data determine (not in a weak direction, relative standard
// deviation <= 10 %) and which they do not, with the reason.
#pragma once

#include <string>
#include <vector>

#include "tuning/fit.h"

namespace yawlab {

// Fills result->gate_passed, gate_failures, determined, undetermined and weak_directions.
void EvaluateQualityGate(const FitOptions& options, FitResult* result);

// The gate as text lines (for stdout and report.md): "quality gate: PASSED" or FAILED with each
// reason, then what the data determine and what they do not.
std::string QualityGateText(const FitResult& result, bool markdown);

}  // namespace yawlab
