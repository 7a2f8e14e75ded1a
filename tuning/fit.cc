#include "tuning/fit.h"

#include <ceres/ceres.h>
#include <ceres/dynamic_autodiff_cost_function.h>
#include <ceres/normal_prior.h>
#include <fmt/format.h>
#include <glog/logging.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "model/dynamics.h"
#include "model/integrator.h"
#include "model/io/json_reader.h"
#include "model/units.h"
#include "sim/simulator.h"
#include "tuning/fit_inputs.h"
#include "tuning/fit_integrate.h"
#include "tuning/fit_internal.h"
#include "tuning/fit_problem.h"
#include "tuning/fit_quality.h"

namespace yawlab {

using namespace fit_internal;  // NOLINT: the fit's shared helpers

namespace {

constexpr double kFreeLagStart_s = 0.02;        // a free steering lag that starts at 0 starts here
constexpr double kContinuityTolerance1 = 1e-3;  // first solve (see Solve)
constexpr double kPriorSigma = 1.0;             // first-segment prior, in state scales
constexpr double kPoorRelativeStd = 0.10;       // warn above this relative standard deviation
constexpr double kNullSpaceWeight = 0.01;       // a parameter "in the null space" above this
// Covariance (DENSE_SVD): rank-deficient when sigma_min / sigma_max < sqrt(this).
constexpr double kMinReciprocalConditionNumber = 1e-14;

// Simulates a whole trace on double from x0; fills the channel values per row (NaN once
// diverged) and, if `states` is not null, the state at every row.
bool SimulateTrace(const PreparedTrace& tr, const VehicleParamsd& p, double mu, const Stated& x0,
                   std::array<std::vector<double>, kNumFitChannels>* values,
                   std::vector<Stated>* states) {
  for (int c = 0; c < kNumFitChannels; ++c) {
    (*values)[c].assign(tr.trace->measured[c].empty() ? 0 : tr.rows(), kNaN);
  }
  if (states != nullptr) states->assign(tr.rows(), Stated{});
  Stated x = x0;
  const bool ok = IntegrateRows(tr, p, mu, 0, tr.rows() - 1, true, &x,
                                [&](int k, const Stated& s, const VehicleOutputs<double>& out) {
                                  for (int c = 0; c < kNumFitChannels; ++c) {
                                    if (!(*values)[c].empty()) {
                                      (*values)[c][k] = ChannelValue(c, s, out);
                                    }
                                  }
                                  if (states != nullptr) (*states)[k] = s;
                                });
  if (!ok) {
    // Blank everything from the first non-finite row on.
    for (int c = 0; c < kNumFitChannels; ++c) {
      bool bad = false;
      for (double& v : (*values)[c]) {
        bad = bad || !std::isfinite(v);
        if (bad) v = kNaN;
      }
    }
  }
  return ok;
}

// The first row's state, guessed from the measurements: measured speed, yaw rate, sideslip, roll
// and wheel speeds where the trace has them; the lateral tire forces and the filtered
// accelerations relaxed to the model's steady values; unmeasured wheels rolling freely.
Stated GuessState(const PreparedTrace& tr, const VehicleParamsd& p, double mu, int row) {
  const FitTrace& f = *tr.trace;
  const auto measured = [&](FitChannel c) {
    const std::vector<double>& v = f.measured[static_cast<int>(c)];
    return v.empty() ? kNaN : v[row];
  };
  double vx = f.vx_mps.empty() ? kNaN : f.vx_mps[row];
  if (!std::isfinite(vx)) vx = 20.0;
  Stated x = InitialState(p, std::max(vx, 1.0));
  x[kVx] = vx;
  if (std::isfinite(measured(FitChannel::kYawRate))) x[kR] = measured(FitChannel::kYawRate);
  if (std::isfinite(measured(FitChannel::kBeta))) {
    x[kVy] = vx * std::tan(measured(FitChannel::kBeta));
  } else if (!f.vy_mps.empty() && std::isfinite(f.vy_mps[row])) {
    x[kVy] = f.vy_mps[row];
  }
  if (std::isfinite(measured(FitChannel::kRoll))) x[kPhi] = measured(FitChannel::kRoll);
  const Inputd u = RowInputs(tr, p, mu, row);
  x[kSteerLag] = u.delta_rw_rad;                                  // the actuator settled
  RelaxFastStates(tr, p, u, row, FirstRelaxedStates(false), &x);  // every fast state
  for (double v : x) {
    if (!std::isfinite(v)) return InitialState(p, std::max(vx, 1.0));
  }
  return x;
}

// ---------------------------------------------------------------------------------------------
// Cost functions.

// Measurement residuals of one segment and its end state, from (theta, z): the autodiff part.
class SegmentFunctor {
 public:
  SegmentFunctor(const FitModel* model, const PreparedTrace* trace, int segment)
      : model_(model), trace_(trace), segment_(segment) {}

  int num_measurements() const { return trace_->MeasurementResiduals(segment_); }
  bool last() const { return segment_ + 1 == trace_->segments(); }
  int num_residuals() const { return num_measurements() + (last() ? 0 : trace_->ns()); }

  template <class T>
  bool operator()(T const* const* blocks, T* residuals) const {
    const PreparedTrace& tr = *trace_;
    T mu;
    const VehicleParams<T> p = model_->Params(blocks[0], &mu);
    const int first = tr.segment_start[segment_];
    const int last_row = tr.segment_start[segment_ + 1];
    // The first segment starts from its slow states, the fast ones relaxed (FirstState).
    State<T> x = segment_ == 0 ? FirstState(tr, p, mu, blocks[1])
                               : StateFromZ(tr, tr.slots, first, blocks[1]);
    int r = 0;
    const auto on_row = [&](int k, const State<T>& s, const VehicleOutputs<T>& out) {
      for (size_t c = 0; c < tr.channels.size(); ++c) {
        const double y = tr.trace->measured[tr.channels[c]][k];
        residuals[r++] = std::isfinite(y)
                             ? model_->Robust((ChannelValue(tr.channels[c], s, out) - T(y)) *
                                              T(1.0 / tr.sigma[c]))
                             : T(0.0);
      }
    };
    if (!IntegrateRows(tr, p, mu, first, last_row, last(), &x, on_row)) return false;
    if (!last()) {
      // x_end / tolerance; SegmentCost subtracts z_next / tolerance.
      for (const StateSlot& slot : tr.slots) {
        residuals[r++] = x[slot.index] * T(1.0 / (model_->continuity_tolerance * slot.scale));
      }
    }
    return true;
  }

 private:
  const FitModel* model_;
  const PreparedTrace* trace_;
  int segment_;
};

// The cost of one segment over the blocks (theta, z_k[, z_{k+1}]): the autodiff functor's
// residuals, with the continuity residuals completed by their linear z_{k+1} term, whose Jacobian
// -I/tolerance is exact (so the Jets need not carry z_{k+1}).
class SegmentCost final : public ceres::CostFunction {
 public:
  SegmentCost(const FitModel* model, const PreparedTrace* trace, int segment)
      : model_(model),
        n_theta_(static_cast<int>(model->free.size())),
        n_state_(segment == 0 ? trace->ns_first() : trace->ns()),
        n_next_(trace->ns()) {
    auto* functor = new SegmentFunctor(model, trace, segment);
    num_measurements_ = functor->num_measurements();
    has_next_ = !functor->last();
    const int residuals = functor->num_residuals();
    inner_ = MakeInner(functor, n_theta_ + n_state_);
    inner_->AddParameterBlock(n_theta_);
    inner_->AddParameterBlock(n_state_);
    inner_->SetNumResiduals(residuals);
    mutable_parameter_block_sizes()->push_back(n_theta_);
    mutable_parameter_block_sizes()->push_back(n_state_);
    if (has_next_) mutable_parameter_block_sizes()->push_back(n_next_);
    set_num_residuals(residuals);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    double* inner_jacobians[2] = {nullptr, nullptr};
    if (jacobians != nullptr) {
      inner_jacobians[0] = jacobians[0];
      inner_jacobians[1] = jacobians[1];
    }
    if (!inner_->Evaluate(parameters, residuals,
                          jacobians != nullptr ? inner_jacobians : nullptr)) {
      return false;
    }
    if (!has_next_) return true;
    const double* z_next = parameters[2];
    const double w = 1.0 / model_->continuity_tolerance;
    for (int j = 0; j < n_next_; ++j) residuals[num_measurements_ + j] -= z_next[j] * w;
    if (jacobians != nullptr && jacobians[2] != nullptr) {
      std::fill(jacobians[2], jacobians[2] + num_residuals() * n_next_, 0.0);
      for (int j = 0; j < n_next_; ++j) jacobians[2][(num_measurements_ + j) * n_next_ + j] = -w;
    }
    return true;
  }

  int num_measurements() const { return num_measurements_; }

 private:
  // The smallest Jet that carries every derivative in one pass (more than 32 takes passes).
  static std::unique_ptr<ceres::DynamicCostFunction> MakeInner(SegmentFunctor* f, int active) {
    if (active <= 8)
      return std::make_unique<ceres::DynamicAutoDiffCostFunction<SegmentFunctor, 8>>(f);
    if (active <= 12)
      return std::make_unique<ceres::DynamicAutoDiffCostFunction<SegmentFunctor, 12>>(f);
    if (active <= 16)
      return std::make_unique<ceres::DynamicAutoDiffCostFunction<SegmentFunctor, 16>>(f);
    if (active <= 20)
      return std::make_unique<ceres::DynamicAutoDiffCostFunction<SegmentFunctor, 20>>(f);
    if (active <= 24)
      return std::make_unique<ceres::DynamicAutoDiffCostFunction<SegmentFunctor, 24>>(f);
    return std::make_unique<ceres::DynamicAutoDiffCostFunction<SegmentFunctor, 32>>(f);
  }

  const FitModel* model_;
  int n_theta_;
  int n_state_;  // z_k: the first segment's slow states, or every state that evolves
  int n_next_;   // z_{k+1}
  int num_measurements_ = 0;
  bool has_next_ = false;
  std::unique_ptr<ceres::DynamicCostFunction> inner_;
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// The problem.

struct FitProblem::Impl {
  FitOptions options;
  FitModel model;
  std::vector<FitTrace> trace_data;
  std::vector<std::unique_ptr<PreparedTrace>> traces;
  std::vector<double> theta;
  std::vector<std::vector<std::vector<double>>> z;  // [trace][segment][slot]
  std::vector<std::vector<double>> z_guess;         // [trace]: first-segment prior centre
  std::vector<Stated> x0_guess;                     // [trace]
  std::vector<std::array<std::vector<double>, kNumFitChannels>> before;  // [trace]
  std::vector<bool> before_ok;
  std::unique_ptr<ceres::Problem> problem;
  struct Block {
    ceres::ResidualBlockId id = nullptr;
    ceres::CostFunction* cost = nullptr;
    std::vector<double*> parameters;
    std::string label;
    int num_measurements = 0;  // leading residuals that are measurements
    int trace = -1;            // segment blocks: trace and segment; priors: -1
    int segment = -1;
  };
  std::vector<Block> blocks;
  double start_mu = 1.0;

  void Build(const std::vector<FitTrace>& in, const VehicleParamsd& start, const FitOptions& o);
  void Covariance(FitResult* result);
  void Curves(FitResult* result) const;
};

void FitProblem::Impl::Build(const std::vector<FitTrace>& in, const VehicleParamsd& start,
                             const FitOptions& o) {
  options = o;
  if (in.empty()) throw InputError("the fit needs at least one trace");
  if (!(options.max_step_s > 0)) throw InputError("max_step_s must be > 0");
  CheckFreeNames(options.free);
  const std::vector<std::string> columns = ChannelColumns();
  for (const auto& [name, sigma] : options.noise) {
    if (std::find(columns.begin(), columns.end(), name) == columns.end()) {
      throw InputError("--noise: '" + name + "' is not a channel" + Suggest(name, columns) +
                       "; channels: " + JoinNames(columns));
    }
    if (!(sigma > 0) || !std::isfinite(sigma)) {
      throw InputError("--noise: " + name + " = " + Format(sigma) + ": a sigma must be > 0");
    }
  }
  if (!(options.friction_coefficient >= kFrictionMin &&
        options.friction_coefficient <= kFrictionMax)) {
    throw InputError("friction coefficient " + Format(options.friction_coefficient) +
                     " is outside [0.05, 1.5]");
  }
  trace_data = in;
  const bool friction_free =
      std::find(options.free.begin(), options.free.end(), kFrictionName) != options.free.end();

  // Friction start: the mean of the traces' mu columns, else the option.
  double mu_sum = 0;
  int mu_n = 0;
  for (const FitTrace& f : trace_data) {
    for (double m : f.mu) {
      mu_sum += m;
      ++mu_n;
    }
  }
  start_mu = friction_free && mu_n > 0 ? mu_sum / mu_n : options.friction_coefficient;

  model.base = start;
  model.fixed_mu = start_mu;
  model.huber = options.loss == FitLoss::kHuber;
  model.huber_a = options.huber_threshold_sigma;
  model.field_to_free.assign(VehicleParamsd::kFieldCount, -1);
  for (const std::string& name : options.free) {
    FreeParameter fp = MakeFreeParameter(name, start, start_mu);
    if (name == "steering_lag_time_constant_s") {
      // At 0 the lag is switched off and has no derivative: a free lag starts at
      // kFreeLagStart_s; below two RK4 sub-steps it would make the integration unstable.
      fp.lower = std::max(fp.lower, 2.0 * options.max_step_s);
      if (fp.start < fp.lower) {
        fp.start = std::max(kFreeLagStart_s, fp.lower);
        fp.scale = fp.start;
        model.base.steering_lag_time_constant_s = fp.start;
      }
    }
    if (fp.field >= 0) model.field_to_free[fp.field] = static_cast<int>(model.free.size());
    if (fp.field2 >= 0) model.field_to_free[fp.field2] = static_cast<int>(model.free.size());
    if (fp.field < 0) model.friction_free = static_cast<int>(model.free.size());
    model.free.push_back(fp);
  }

  for (size_t t = 0; t < trace_data.size(); ++t) {
    traces.push_back(std::make_unique<PreparedTrace>(
        PrepareTrace(trace_data[t], static_cast<int>(t), options, friction_free, model.base)));
  }

  // The first simulation with the start parameters: the "before" curves and the initial states
  // of the later segments.
  for (const auto& tr : traces) {
    const Stated x0 = GuessState(*tr, model.base, start_mu, 0);
    x0_guess.push_back(x0);
    std::array<std::vector<double>, kNumFitChannels> values;
    std::vector<Stated> states;
    before_ok.push_back(SimulateTrace(*tr, model.base, start_mu, x0, &values, &states));
    before.push_back(values);
    std::vector<std::vector<double>> zs;
    for (int s = 0; s < tr->segments(); ++s) {
      const int row = tr->segment_start[s];
      bool finite = true;
      for (double v : states[row]) finite = finite && std::isfinite(v);
      const Stated xs =
          s == 0 ? x0 : (finite ? states[row] : GuessState(*tr, model.base, start_mu, row));
      zs.push_back(ZFromState(s == 0 ? tr->first_slots : tr->slots, xs));
    }
    z_guess.push_back(zs.front());
    z.push_back(zs);
  }

  if (model.free.empty()) return;
  theta.resize(model.free.size());
  for (size_t j = 0; j < model.free.size(); ++j)
    theta[j] = model.free[j].start / model.free[j].scale;

  problem = std::make_unique<ceres::Problem>();
  problem->AddParameterBlock(theta.data(), static_cast<int>(theta.size()));
  for (size_t j = 0; j < model.free.size(); ++j) {
    problem->SetParameterLowerBound(theta.data(), static_cast<int>(j),
                                    model.free[j].lower / model.free[j].scale);
    problem->SetParameterUpperBound(theta.data(), static_cast<int>(j),
                                    model.free[j].upper / model.free[j].scale);
  }
  for (size_t t = 0; t < traces.size(); ++t) {
    const PreparedTrace& tr = *traces[t];
    for (int s = 0; s < tr.segments(); ++s) {
      auto* cost = new SegmentCost(&model, &tr, s);
      Block b;
      b.cost = cost;
      b.parameters.push_back(theta.data());
      b.parameters.push_back(z[t][s].data());
      if (s + 1 < tr.segments()) b.parameters.push_back(z[t][s + 1].data());
      b.label = "trace " + std::to_string(t) + " segment " + std::to_string(s);
      b.num_measurements = cost->num_measurements();
      b.trace = static_cast<int>(t);
      b.segment = s;
      b.id = problem->AddResidualBlock(cost, nullptr, b.parameters);
      blocks.push_back(b);
    }
    Eigen::MatrixXd a = Eigen::MatrixXd::Identity(tr.ns_first(), tr.ns_first()) / kPriorSigma;
    Eigen::VectorXd centre = Eigen::Map<const Eigen::VectorXd>(z_guess[t].data(), tr.ns_first());
    auto* prior = new ceres::NormalPrior(a, centre);
    Block b;
    b.cost = prior;
    b.parameters.push_back(z[t][0].data());
    b.label = "trace " + std::to_string(t) + " prior";
    b.id = problem->AddResidualBlock(prior, nullptr, b.parameters);
    blocks.push_back(b);
  }
}

void FitProblem::Impl::Covariance(FitResult* result) {
  const int n = static_cast<int>(theta.size());
  int threads = options.num_threads > 0 ? options.num_threads
                                        : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, threads);

  // The post-fit measurement residuals (in sigma units, Huber's transform undone), for the
  // reduced chi-square and, with the Huber loss, a robust residual scale.
  std::vector<double> normalized;
  bool any_estimated = false;
  for (const auto& tr : traces) {
    for (size_t c = 0; c < tr->channels.size(); ++c) {
      any_estimated = any_estimated || !tr->sigma_given[c];
    }
  }
  {
    ceres::Problem::EvaluateOptions eo;
    eo.num_threads = threads;
    for (const Block& b : blocks) eo.residual_blocks.push_back(b.id);
    std::vector<double> residuals;
    double cost = 0;
    problem->Evaluate(eo, &cost, &residuals, nullptr, nullptr);
    size_t offset = 0;
    const double a = model.huber_a;
    for (const Block& b : blocks) {
      if (b.trace >= 0) {
        const PreparedTrace& tr = *traces[b.trace];
        int i = 0;
        for (int k = tr.segment_start[b.segment]; k < tr.SegmentEnd(b.segment); ++k) {
          for (int c : tr.channels) {
            const double e = residuals[offset + i++];
            if (!std::isfinite(tr.trace->measured[c][k])) continue;
            const bool robust = model.huber && std::abs(e) > a;
            normalized.push_back(robust ? std::copysign((e * e + a * a) / (2.0 * a), e) : e);
          }
        }
      }
      offset += b.cost->num_residuals();
    }
  }
  double ssq = 0;
  for (double e : normalized) ssq += e * e;
  int dof = static_cast<int>(normalized.size()) - n;
  for (const auto& tr : traces) dof -= tr->ns_first();
  result->reduced_chi_square = dof > 0 ? ssq / dof : kNaN;
  result->covariance_scale = 1.0;
  if (any_estimated && model.huber && !normalized.empty()) {
    // Outliers inflate the chi-square; 1.4826 * MAD is the residual scale of the inliers.
    std::vector<double> abs_e;
    for (double e : normalized) abs_e.push_back(std::abs(e));
    std::nth_element(abs_e.begin(), abs_e.begin() + abs_e.size() / 2, abs_e.end());
    const double scale = 1.482602218505602 * abs_e[abs_e.size() / 2];
    result->covariance_scale = scale * scale;
  } else if (any_estimated && std::isfinite(result->reduced_chi_square)) {
    result->covariance_scale = result->reduced_chi_square;
  }

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.min_reciprocal_condition_number = kMinReciprocalConditionNumber;
  co.null_space_rank = 0;
  co.num_threads = threads;
  const std::vector<std::pair<const double*, const double*>> wanted = {
      {theta.data(), theta.data()}};
  std::vector<bool> determined(n, true);
  Eigen::MatrixXd cov = Eigen::MatrixXd::Constant(n, n, kNaN);
  bool ok = false;
  {
    // A rank-deficient Jacobian makes Ceres log an error through glog; the fit reports it as a
    // warning of its own, naming the parameters, so glog is quiet for this one call.
    const int min_log_level = FLAGS_minloglevel;
    FLAGS_minloglevel = google::GLOG_FATAL;
    ceres::Covariance covariance(co);
    if (covariance.Compute(wanted, problem.get())) {
      ok = covariance.GetCovarianceBlock(theta.data(), theta.data(), cov.data());
    }
    FLAGS_minloglevel = min_log_level;
  }
  if (!ok) {
    result->rank_deficient = true;
    // Which parameters lie in the Jacobian's null space: eigenvectors of J^T J (columns theta,
    // then every z block) whose eigenvalue is below the threshold Covariance::Compute applies.
    ceres::Problem::EvaluateOptions eo;
    eo.num_threads = threads;
    eo.parameter_blocks.push_back(theta.data());
    for (auto& trace_z : z) {
      for (auto& zs : trace_z) eo.parameter_blocks.push_back(zs.data());
    }
    ceres::CRSMatrix crs;
    double cost = 0;
    problem->Evaluate(eo, &cost, nullptr, nullptr, &crs);
    Eigen::MatrixXd jtj = Eigen::MatrixXd::Zero(crs.num_cols, crs.num_cols);
    for (int r = 0; r < crs.num_rows; ++r) {
      for (int i = crs.rows[r]; i < crs.rows[r + 1]; ++i) {
        for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
          jtj(crs.cols[i], crs.cols[k]) += crs.values[i] * crs.values[k];
        }
      }
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(jtj);
    const Eigen::VectorXd& lambda = eigen.eigenvalues();  // ascending
    const double cut = lambda(lambda.size() - 1) * kMinReciprocalConditionNumber;
    std::vector<std::string> names;
    for (int j = 0; j < n; ++j) {
      double weight = 0;
      for (int k = 0; k < lambda.size() && lambda(k) <= cut; ++k) {
        weight += eigen.eigenvectors()(j, k) * eigen.eigenvectors()(j, k);
      }
      if (weight > kNullSpaceWeight) {
        determined[j] = false;
        names.push_back(model.free[j].name);
      }
    }
    std::string message = "covariance is rank-deficient: ";
    if (names.empty()) {
      message += "the traces do not determine some combination of the free parameters";
    } else {
      message += "the traces do not determine " + JoinNames(names);
      if (std::find(names.begin(), names.end(), kFrictionName) != names.end()) {
        message +=
            " (friction is not excited: the tires never reach the friction limit in these "
            "traces, so the model's forces do not depend on mu; fix it with --mu or add a trace "
            "that reaches the limit)";
      }
      message += "; their estimates are the start values and have no standard deviation";
    }
    result->warnings.push_back(message);
    co.null_space_rank = -1;  // pseudo-inverse for the determined ones
    ceres::Covariance covariance(co);
    if (covariance.Compute(wanted, problem.get())) {
      covariance.GetCovarianceBlock(theta.data(), theta.data(), cov.data());
    }
  }
  result->correlation.assign(n, std::vector<double>(n, kNaN));
  for (int i = 0; i < n; ++i) {
    const double var = cov(i, i) * result->covariance_scale;
    result->parameters[i].std_dev =
        determined[i] && var >= 0 ? std::sqrt(var) * model.free[i].scale : kNaN;
    for (int j = 0; j < n; ++j) {
      if (determined[i] && determined[j] && cov(i, i) > 0 && cov(j, j) > 0) {
        result->correlation[i][j] = cov(i, j) / std::sqrt(cov(i, i) * cov(j, j));
      }
    }
  }
}

// The free simulations of every trace: before (start parameters, guessed state) and after
// (fitted, fitted state), with each channel's quality.
void FitProblem::Impl::Curves(FitResult* result) const {
  for (size_t t = 0; t < traces.size(); ++t) {
    const PreparedTrace& tr = *traces[t];
    FitCurves curves;
    curves.file = tr.trace->file;
    curves.t_s = tr.trace->t_s;
    for (int c = 0; c < kNumFitChannels; ++c) {
      const bool used = std::find(tr.channels.begin(), tr.channels.end(), c) != tr.channels.end();
      if (used) curves.measured[c] = tr.trace->measured[c];
    }
    curves.before = before[t];
    if (!before_ok[t]) {
      result->warnings.push_back(tr.trace->file +
                                 ": the simulation with the start parameters diverged");
    }
    if (result->solved) {
      const Stated x0 =
          FirstState(tr, result->vehicle, result->friction_coefficient, z[t][0].data());
      if (!SimulateTrace(tr, result->vehicle, result->friction_coefficient, x0, &curves.after,
                         nullptr)) {
        result->warnings.push_back(tr.trace->file +
                                   ": the simulation with the fitted parameters diverged");
        result->ok = false;
      }
    } else {
      curves.after = curves.before;
    }
    for (int c = 0; c < kNumFitChannels; ++c) {
      if (curves.measured[c].empty()) {
        curves.before[c].clear();
        curves.after[c].clear();
      }
    }
    for (size_t c = 0; c < tr.channels.size(); ++c) {
      FitChannelReport ch;
      ch.trace = static_cast<int>(t);
      ch.channel = ChannelAt(tr.channels[c]);
      ch.sigma = tr.sigma[c];
      ch.sigma_given = tr.sigma_given[c];
      ch.samples = tr.valid[c];
      ch.before = Quality(curves.measured[tr.channels[c]], curves.before[tr.channels[c]]);
      ch.after = Quality(curves.measured[tr.channels[c]], curves.after[tr.channels[c]]);
      result->channels.push_back(ch);
    }
    result->curves.push_back(std::move(curves));
  }
}

FitProblem::FitProblem(const std::vector<FitTrace>& traces, const VehicleParamsd& start,
                       const FitOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->Build(traces, start, options);
}

FitProblem::~FitProblem() = default;

std::vector<FitProblem::CostBlock> FitProblem::CostBlocks() const {
  std::vector<CostBlock> out;
  for (const Impl::Block& b : impl_->blocks) out.push_back({b.cost, b.parameters, b.label});
  return out;
}

FitResult FitProblem::Solve() {
  Impl& m = *impl_;
  FitResult result;
  result.start_vehicle = m.model.base;
  result.vehicle = m.model.base;
  result.friction_coefficient = m.start_mu;
  result.friction_free = m.model.friction_free >= 0;
  for (const auto& tr : m.traces) {
    result.trace_files.push_back(tr->trace->file);
    result.trace_modes.push_back(tr->torques ? "torques" : "prescribed speed");
    result.trace_segments.push_back(tr->segments());
  }
  for (const FreeParameter& fp : m.model.free) {
    FitParameterReport p;
    p.name = fp.name;
    p.unit = fp.unit;
    p.start = fp.start;
    p.estimate = fp.start;
    p.std_dev = kNaN;
    p.lower = fp.lower;
    p.upper = fp.upper;
    result.parameters.push_back(p);
  }
  if (m.problem != nullptr) {
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    // With bounds, Ceres line-searches along the projected step; the default cubic interpolation
    // evaluates the gradient (a whole Jacobian) at every trial point, quadratic only the cost.
    so.line_search_interpolation_type = ceres::QUADRATIC;
    so.max_num_iterations = m.options.max_iterations;
    so.num_threads = m.options.num_threads > 0
                         ? m.options.num_threads
                         : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    so.minimizer_progress_to_stdout = m.options.verbose;
    so.logging_type = m.options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
    // The stop request, polled by Ceres after every iteration of either stage.
    struct StopCallback : ceres::IterationCallback {
      const std::function<bool(int)>* stop;
      const int* done_before;  // iterations of the stages already finished
      bool fired = false;
      ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
        if (!(*stop) || !(*stop)(*done_before + it.iteration)) return ceres::SOLVER_CONTINUE;
        fired = true;
        return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
      }
    } stop_callback;
    stop_callback.stop = &m.options.stop_requested;
    stop_callback.done_before = &result.iterations;
    so.callbacks.push_back(&stop_callback);
    // Progress on stderr once the solve has run for a second (a short fit stays quiet; stdout
    // and the files never carry timings).
    struct ProgressCallback : ceres::IterationCallback {
      const int* done_before;
      std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
      bool enabled = true;
      ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (enabled && elapsed > 1.0) {
          fmt::print(stderr, "yawlab fit: iteration {}, cost {:.6g}, elapsed {:.1f} s\n",
                     *done_before + it.iteration, it.cost, elapsed);
        }
        return ceres::SOLVER_CONTINUE;
      }
    } progress_callback;
    progress_callback.done_before = &result.iterations;
    progress_callback.enabled = m.options.progress;
    so.callbacks.push_back(&progress_callback);
    // Continuation on the continuity penalty: a loose one first (the segments may open gaps of a
    // thousandth of each state's scale, so Levenberg-Marquardt takes long steps), then the tight
    // one from there (gaps of 1e-5: the result is the single-shooting one).
    ceres::Solver::Summary summary;
    bool has_continuity = false;
    for (const auto& tr : m.traces) has_continuity = has_continuity || tr->segments() > 1;
    result.iterations = 0;
    result.solve_time_s = 0;
    if (has_continuity) {
      m.model.continuity_tolerance = kContinuityTolerance1;
      ceres::Solve(so, m.problem.get(), &summary);
      if (m.options.verbose) fmt::print("{}\n", summary.FullReport());
      result.iterations += static_cast<int>(summary.iterations.size()) - 1;
      result.solve_time_s += summary.total_time_in_seconds;
    }
    const double loose_initial_cost = summary.initial_cost;
    m.model.continuity_tolerance = kContinuityTolerance;  // the problem the report describes
    if (!stop_callback.fired) {
      ceres::Solve(so, m.problem.get(), &summary);
      if (m.options.verbose) fmt::print("{}\n", summary.FullReport());
      result.iterations += static_cast<int>(summary.iterations.size()) - 1;
      result.solve_time_s += summary.total_time_in_seconds;
    }
    result.solved = true;
    result.interrupted = stop_callback.fired;
    result.converged = !result.interrupted && summary.termination_type == ceres::CONVERGENCE;
    result.initial_cost = has_continuity ? loose_initial_cost : summary.initial_cost;
    result.final_cost = summary.final_cost;
    result.termination = ceres::TerminationTypeToString(summary.termination_type);
    result.solver_message = summary.message;
    result.num_residuals = summary.num_residuals;
    result.num_unknowns = summary.num_parameters;
    result.ok = summary.termination_type != ceres::FAILURE;
    if (result.interrupted) {
      result.warnings.push_back("interrupted after " + std::to_string(result.iterations) +
                                " iterations: the estimates are the best iterate so far, not "
                                "converged");
    } else if (!result.converged) {
      result.warnings.push_back("the solver did not converge: " + summary.message);
    }
    double mu = 0;
    result.vehicle = m.model.Params(m.theta.data(), &mu);
    if (result.friction_free) result.friction_coefficient = mu;
    for (size_t j = 0; j < m.model.free.size(); ++j) {
      FitParameterReport& p = result.parameters[j];
      p.estimate = m.theta[j] * m.model.free[j].scale;
      const double tol = 1e-6 * std::max(1.0, std::abs(p.upper - p.lower));
      p.at_bound = p.estimate <= p.lower + tol || p.estimate >= p.upper - tol;
    }
    if (summary.termination_type != ceres::FAILURE) m.Covariance(&result);
    for (const FitParameterReport& p : result.parameters) {
      if (p.at_bound) {
        result.warnings.push_back(p.name + " = " + Format(p.estimate) + " is at its bound [" +
                                  Format(p.lower) + ", " + Format(p.upper) +
                                  "]: the data push it further; its standard deviation ignores the "
                                  "bound");
      } else if (std::isfinite(p.std_dev) && p.std_dev > kPoorRelativeStd * std::abs(p.estimate)) {
        result.warnings.push_back(p.name + " is poorly determined: standard deviation " +
                                  Format(p.std_dev, 3) + " " + p.unit + " (" +
                                  Format(100.0 * p.std_dev / std::abs(p.estimate), 3) +
                                  " % of the estimate)");
      }
    }
  }

  m.Curves(&result);
  return result;
}

FitResult FitVehicle(const std::vector<FitTrace>& traces, const VehicleParamsd& start,
                     const FitOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  FitProblem problem(traces, start, options);
  FitResult result = problem.Solve();
  EvaluateQualityGate(options, &result);
  result.total_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace yawlab
