#include "validation/smoothest_line.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace yawlab {
namespace {

constexpr double kGrid_m = 0.5;
constexpr double kTolerance_m = 1e-3;

// One linear constraint a . y <= b with three non-zeros (a corner's lateral position is
// y_i + d (y_{i+1} - y_{i-1}) / 2h, shifted by the half width).
struct Row {
  int i;  // centre index: entries at i - 1, i, i + 1
  double a_prev, a_mid, a_next;
  double b;
  double Value(const Eigen::VectorXd& y) const {
    return a_prev * y(i - 1) + a_mid * y(i) + a_next * y(i + 1);
  }
};

}  // namespace

SmoothestLine SolveSmoothestLine(const std::vector<Gate>& gates, const LineBody& body,
                                 double margin_m) {
  if (gates.empty()) throw std::invalid_argument("smoothest line: no gate");
  double first = gates.front().start_x_m, last = gates.front().end_x_m;
  for (const Gate& g : gates) {
    if (g.right_y_m - g.left_y_m < 2.0 * (body.half_width_m + body.clearance_m)) {
      throw std::invalid_argument("smoothest line: the gate at x = " + std::to_string(g.start_x_m) +
                                  " m is narrower than the body and its clearance");
    }
    first = std::min(first, g.start_x_m);
    last = std::max(last, g.end_x_m);
  }
  const double x0 = first - body.front_m - margin_m;
  const int n = static_cast<int>(std::ceil((last + body.rear_m + margin_m - x0) / kGrid_m)) + 1;
  SmoothestLine line;
  line.x_m.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) line.x_m[static_cast<size_t>(i)] = x0 + i * kGrid_m;

  // The gate constraints, both sides, every corner.
  std::vector<Row> rows;
  const double slope = 1.0 / (2.0 * kGrid_m);
  for (int i = 1; i + 1 < n; ++i) {
    for (double d : {body.front_m, -body.rear_m}) {
      const double corner_x = line.x_m[static_cast<size_t>(i)] + d;
      for (const Gate& g : gates) {
        if (corner_x < g.start_x_m || corner_x > g.end_x_m) continue;
        // y_i + d y'_i + half <= right - clearance;  -(y_i + d y'_i - half) <= -(left + clearance)
        rows.push_back(
            {i, -d * slope, 1.0, d * slope, g.right_y_m - body.clearance_m - body.half_width_m});
        rows.push_back(
            {i, d * slope, -1.0, -d * slope, -(g.left_y_m + body.clearance_m + body.half_width_m)});
      }
    }
  }

  // The objective: squared second differences (curvature at small slopes), and the ends held
  // straight: y_0 = y_1 = 0, y_{n-1} = y_{n-2} (rows of a large weight).
  Eigen::MatrixXd h0 = Eigen::MatrixXd::Zero(n, n);
  const double c = 1.0 / (kGrid_m * kGrid_m);
  for (int i = 1; i + 1 < n; ++i) {
    const int k[3] = {i - 1, i, i + 1};
    const double w[3] = {c, -2.0 * c, c};
    for (int p = 0; p < 3; ++p) {
      for (int q = 0; q < 3; ++q) h0(k[p], k[q]) += w[p] * w[q];
    }
  }
  const double hold = 1e6;
  h0(0, 0) += hold;
  h0(1, 1) += hold;
  h0(n - 1, n - 1) += hold;
  h0(n - 2, n - 2) += hold;
  h0(n - 1, n - 2) -= hold;
  h0(n - 2, n - 1) -= hold;

  // Quadratic penalty on the violated rows; the active set is re-read until it settles, then the
  // penalty is raised.
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
  for (double rho = 1e2; rho <= 1e12; rho *= 100.0) {
    for (int iteration = 0; iteration < 100; ++iteration) {
      Eigen::MatrixXd h = h0;
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
      int active = 0;
      for (const Row& r : rows) {
        if (r.Value(y) <= r.b) continue;
        ++active;
        const int k[3] = {r.i - 1, r.i, r.i + 1};
        const double a[3] = {r.a_prev, r.a_mid, r.a_next};
        for (int p = 0; p < 3; ++p) {
          rhs(k[p]) += rho * a[p] * r.b;
          for (int q = 0; q < 3; ++q) h(k[p], k[q]) += rho * a[p] * a[q];
        }
      }
      const Eigen::VectorXd next = h.ldlt().solve(rhs);
      const double change = (next - y).cwiseAbs().maxCoeff();
      y = next;
      if (active > 0 && change < 1e-9) break;
      if (active == 0 && iteration > 0) break;
    }
    double worst = 0.0;
    for (const Row& r : rows) worst = std::max(worst, r.Value(y) - r.b);
    line.max_violation_m = worst;
    if (worst < kTolerance_m) break;
  }
  line.y_m.assign(y.data(), y.data() + n);
  for (int i = 1; i + 1 < n; ++i) {
    const double d1 = (y(i + 1) - y(i - 1)) * slope;
    const double d2 = (y(i - 1) - 2.0 * y(i) + y(i + 1)) * c;
    line.peak_curvature_per_m =
        std::max(line.peak_curvature_per_m, std::abs(d2) / std::pow(1.0 + d1 * d1, 1.5));
  }
  return line;
}

}  // namespace yawlab
