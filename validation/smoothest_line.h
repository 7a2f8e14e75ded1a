// The smoothest line through a lane-change course: the CG path y(x) of least integrated squared
// curvature that keeps the body's four corners inside every gate, with a clearance.
//
// Why. A line through the lane centres with blends across the free sections asks, in ISO 3888-2,
// for a lateral acceleration of 0.09 v^2 (19.5 m/s^2 at 53 km/h): no car can follow it, and the
// pass speed then rates how a driver cuts the line more than the car. This line is what a test
// driver learns to drive: it uses the slack of every lane and crosses the gates at an angle.
//
// Problem. On a grid x_i = x0 + i h (h = 0.5 m), minimise sum_i ((y_{i-1} - 2 y_i + y_{i+1}) /
// h^2)^2 subject to, for each body corner at longitudinal offset d from the CG (front: a + front
// overhang, rear: -(b + rear overhang)) and lateral +-W/2, at every grid point whose corner
// x_i + d lies in a gated section:
//   left + clearance <= y_i + d * y'_i +- W/2 <= right - clearance,  y'_i = (y_{i+1} - y_{i-1}) /
//   2h
// (small heading angles: cos psi ~ 1, sin psi ~ y'), with y = 0 and y' = 0 at the start and
// y' = 0 at the end. The constraints are linear, so this is a convex quadratic programme, solved
// by a quadratic penalty on the violated constraints with the penalty raised until the largest
// violation is below 1 mm. The grid spans the gated sections plus `margin_m` on both sides.
#pragma once

#include <vector>

namespace yawlab {

struct Gate {
  double start_x_m, end_x_m;   // along the course
  double left_y_m, right_y_m;  // boundaries, left < right (SAE: y to the right)
};

struct LineBody {
  double front_m = 0.0;  // CG to the front of the body, > 0
  double rear_m = 0.0;   // CG to the rear of the body, > 0
  double half_width_m = 0.0;
  double clearance_m = 0.0;  // kept from every boundary
};

struct SmoothestLine {
  std::vector<double> x_m, y_m;  // the grid and the line on it
  double max_violation_m = 0.0;  // largest corner excess over (boundary - clearance) left
  double peak_curvature_per_m = 0.0;
};

// Throws std::invalid_argument when there is no gate, or a gate narrower than the body plus twice
// the clearance.
SmoothestLine SolveSmoothestLine(const std::vector<Gate>& gates, const LineBody& body,
                                 double margin_m = 15.0);

}  // namespace yawlab
