// Driver steering profiles: the steering-wheel angle (deg, positive turns right) as a function of
// time. The paper's J-turn and double lane change (section 4; docs/validation.md, "The paper's
// scenarios"), the standard tests' sine with dwell and slowly increasing steer, and a
// piecewise-linear table for measured inputs.
#pragma once

#include <string>
#include <vector>

namespace yawlab {

struct SteeringProfile {
  enum class Kind {
    kRamp,           // 0 until start_s, linear to amplitude at end_s, then held (J-turn)
    kStep,           // 0 until start_s, then amplitude reached at rate_deg_per_s (ISO 7401)
    kSine,           // amplitude*sin(2*pi*(t - start_s)/period_s) for `cycles` periods, else 0
    kPaperDlc,       // one sine period from start_s, pause_s of zero, then the same sine negated
    kSineWithDwell,  // FMVSS 126: 0.7 Hz sine, dwell at the second peak (see maneuver.cc)
    kIncreasing,     // 0 until start_s, then rate_deg_per_s*(t - start_s), capped at |amplitude|
                     // (the direction is the sign of the rate)
    kTable,          // piecewise-linear through (time_s, steer_sw_deg), held at the ends
  };
  Kind kind = Kind::kRamp;
  double start_s = 0.0;
  double end_s = 0.0;           // ramp
  double amplitude_deg = 0.0;   // signed: the first peak's direction
  double period_s = 1.0;        // sine, paper_dlc
  double cycles = 1.0;          // sine
  double pause_s = 0.0;         // paper_dlc
  double rate_deg_per_s = 0.0;  // step (0 = instantaneous), increasing
  double frequency_hz = 0.7;    // sine_with_dwell
  double dwell_s = 0.5;         // sine_with_dwell
  std::vector<double> table_time_s;
  std::vector<double> table_steer_deg;

  // Steering-wheel angle in degrees at time t_s.
  double SteerSwDeg(double t_s) const;
  // The time the profile ends its motion (for reporting, e.g. COS of the sine with dwell).
  double EndOfMotion_s() const;
  static const char* KindName(Kind kind);
};

}  // namespace yawlab
