// FMVSS 126 (validation/fmvss126.h): the sine-with-dwell profile against hand-computed points,
// the filters, BOS/COS detection on synthetic signals, the criteria on a synthetic yaw rate with
// known ratios, the amplitude series and A from a synthetic slowly increasing steer.
#include "validation/fmvss126.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/io/scenario_io.h"

namespace yawlab {
namespace {

constexpr double kPi = 3.14159265358979323846;

Scenario Base() {
  return LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/standard/base_80kmh_mu1.json");
}

std::vector<double> Times(double dt, double end) {
  std::vector<double> t;
  for (long i = 0; i * dt <= end + 1e-12; ++i) t.push_back(i * dt);
  return t;
}

// 0.7 Hz, A = 100 deg, start 1 s: the period is 1/0.7 = 1.428571 s, so the first peak is at
// 1 + 0.357143 s, the second (-A) at 1 + 1.071429 s, held to 1.571429 s + 1 s, back through zero
// at COS = 1 + 1.428571 + 0.5 = 2.928571 s.
TEST(SineWithDwell, ProfileMatchesHandComputedPoints) {
  const Fmvss126Config c;
  const Scenario s = SineWithDwellScenario(Base(), 100.0, c);
  const SteeringProfile& p = s.steering;
  EXPECT_DOUBLE_EQ(p.SteerSwDeg(0.99), 0.0);
  EXPECT_NEAR(p.SteerSwDeg(1.0 + 0.357142857), 100.0, 1e-6);                   // first peak
  EXPECT_NEAR(p.SteerSwDeg(1.0 + 0.714285714), 0.0, 1e-6);                     // reversal
  EXPECT_NEAR(p.SteerSwDeg(1.0 + 1.071428571), -100.0, 1e-6);                  // second peak
  EXPECT_DOUBLE_EQ(p.SteerSwDeg(1.0 + 1.071428571 + 0.25), -100.0);            // dwell
  EXPECT_DOUBLE_EQ(p.SteerSwDeg(1.0 + 1.071428571 + 0.4999), -100.0);          // dwell end
  EXPECT_NEAR(p.SteerSwDeg(1.0 + 1.25 + 0.5), -100.0 * std::sqrt(0.5), 1e-6);  // 7/8 period
  EXPECT_NEAR(p.SteerSwDeg(2.928571), 0.0, 1e-3);                              // COS
  EXPECT_DOUBLE_EQ(p.SteerSwDeg(3.0), 0.0);
  EXPECT_NEAR(p.EndOfMotion_s(), 2.928571429, 1e-8);
  // At 30 deg and 0.1 s into the steer: 30 sin(2 pi 0.7 0.1) = 30 sin(0.439823) = 12.7734 deg.
  const Scenario small = SineWithDwellScenario(Base(), -30.0, c);
  EXPECT_NEAR(small.steering.SteerSwDeg(1.1), -30.0 * std::sin(0.4398229715), 1e-9);
  EXPECT_NEAR(small.steering.SteerSwDeg(1.1), -12.7734, 1e-4);
  // The run records COS + 1.75 s and the filters' margin.
  EXPECT_GT(s.duration_s, p.EndOfMotion_s() + 1.75 + 0.5);
  EXPECT_DOUBLE_EQ(s.initial_speed_mps, 80.0 / 3.6);
  EXPECT_DOUBLE_EQ(s.drive_torque_Nm, 0.0);  // coasting
  EXPECT_DOUBLE_EQ(s.friction.mu, 1.0);
}

TEST(Filters, ZeroPhaseButterworthHasHalfGainAtCutoffUnitGainAtDcAndNoPhase) {
  const double fs = 200.0;
  const std::vector<double> t = Times(1.0 / fs, 20.0);
  for (double f : {1.0, 6.0, 12.0}) {
    std::vector<double> x;
    for (double ti : t) x.push_back(3.0 + std::sin(2.0 * kPi * f * ti));
    const std::vector<double> y = ZeroPhaseButterworth(x, fs, 6.0, 6);
    // Amplitude and phase from the middle 10 s (away from the padded ends).
    double c = 0, s = 0, mean = 0;
    int n = 0;
    for (size_t i = 0; i < t.size(); ++i) {
      if (t[i] < 5.0 || t[i] >= 15.0) continue;
      c += (y[i] - 3.0) * std::cos(2.0 * kPi * f * t[i]);
      s += (y[i] - 3.0) * std::sin(2.0 * kPi * f * t[i]);
      mean += y[i];
      ++n;
    }
    const double gain = 2.0 * std::hypot(c, s) / n;
    const double expected = 1.0 / (1.0 + std::pow(f / 6.0, 12));  // |H|^2 of a 6th order
    EXPECT_NEAR(gain, expected, 2e-3) << f << " Hz";
    EXPECT_NEAR(mean / n, 3.0, 1e-3);
    if (gain > 0.1) {
      EXPECT_NEAR(std::atan2(c, s), 0.0, 1e-3) << "phase at " << f << " Hz";
    }
  }
}

// A synthetic run: steering = offset + the exact sine with dwell sampled at 200 Hz.
Fmvss126Signals SyntheticRun(double amplitude, double offset_deg) {
  const Fmvss126Config c;
  const Scenario s = SineWithDwellScenario(Base(), amplitude, c);
  Fmvss126Signals sig;
  sig.t_s = Times(c.log_dt_s, s.duration_s);
  for (double t : sig.t_s) {
    sig.steer_sw_deg.push_back(offset_deg + s.steering.SteerSwDeg(t));
    sig.yaw_rate_degps.push_back(0.0);
    sig.ay_mps2.push_back(0.0);
    sig.beta_rad.push_back(0.0);  // no spin unless a test says otherwise
  }
  return sig;
}

TEST(Fmvss126Events, BosReversalAndCosOnTheExactProfileWithAnOffset) {
  const Fmvss126Config c;
  const double w = 2.0 * kPi * 0.7;
  for (double amplitude : {-60.0, 150.0}) {
    const Fmvss126Signals sig = SyntheticRun(amplitude, 2.0);  // a 2 deg sensor offset
    const Fmvss126Events e = DetectEvents(sig.t_s, sig.steer_sw_deg, c);
    ASSERT_TRUE(e.ok) << e.error;
    EXPECT_EQ(e.direction, amplitude < 0 ? -1 : 1);
    // The steering rate (0.1 s average) passes 75 deg/s within 50 ms of the start of steer.
    EXPECT_GT(e.zeroing_end_s, 0.95);
    EXPECT_LT(e.zeroing_end_s, 1.02);
    // Zeroed, the 2 deg offset is gone: BOS where |A| sin(w t) = 5 deg.
    EXPECT_NEAR(e.bos_s, 1.0 + std::asin(5.0 / std::abs(amplitude)) / w, 1e-4);
    EXPECT_NEAR(e.reversal_s, 1.0 + 0.5 / 0.7, 1e-4);
    // The exact profile reaches zero at COS and stays there: the crossing found lies on the
    // first 5 ms sample at zero (2.930 s), at most one sample after COS.
    EXPECT_GE(e.cos_s, 1.0 + 1.0 / 0.7 + 0.5 - 1e-9);
    EXPECT_LE(e.cos_s, 1.0 + 1.0 / 0.7 + 0.5 + 0.005);
  }
}

TEST(Fmvss126Events, TheTenHertzFilterMovesCosByLessThanTwentyMilliseconds) {
  const Fmvss126Config c;
  const Fmvss126Signals sig = SyntheticRun(100.0, 0.0);
  const std::vector<double> filtered = ZeroPhaseButterworth(sig.steer_sw_deg, 200.0, 10.0, 6);
  const Fmvss126Events e = DetectEvents(sig.t_s, filtered, c);
  ASSERT_TRUE(e.ok) << e.error;
  EXPECT_NEAR(e.cos_s, 2.928571, 0.02);
  EXPECT_GE(e.cos_s, 2.928571 - 1e-3);  // the rounded corner reaches zero late, not early
  EXPECT_NEAR(e.bos_s, 1.0 + std::asin(0.05) / (2.0 * kPi * 0.7), 0.005);
}

TEST(Fmvss126Events, ASineTooSmallToHoldTheRateIsProcessedFromItsFirstExceedance) {
  const Fmvss126Config c;
  EXPECT_NEAR(MinAmplitudeHoldingRateDeg(c), 26.75, 0.01);
  // 25 deg: the rate passes 75 deg/s at once but falls below it within 200 ms.
  const Fmvss126Signals small = SyntheticRun(25.0, 0.0);
  const Fmvss126Events e = DetectEvents(small.t_s, small.steer_sw_deg, c);
  ASSERT_TRUE(e.ok) << e.error;
  EXPECT_FALSE(e.rate_hold_met);
  EXPECT_GT(e.zeroing_end_s, 0.95);
  EXPECT_LT(e.zeroing_end_s, 1.05);
  EXPECT_NEAR(e.bos_s, 1.0 + std::asin(5.0 / 25.0) / (2.0 * kPi * 0.7), 1e-3);
  // 40 deg holds it: the standard's own check applies.
  const Fmvss126Signals large = SyntheticRun(40.0, 0.0);
  EXPECT_TRUE(DetectEvents(large.t_s, large.steer_sw_deg, c).rate_hold_met);
}

TEST(Fmvss126Events, SlowSteeringHasNoZeroingRange) {
  const Fmvss126Config c;
  std::vector<double> t = Times(0.005, 6.0), steer;
  for (double ti : t) steer.push_back(ti > 1.0 ? 13.5 * (ti - 1.0) : 0.0);  // the SIS ramp
  const Fmvss126Events e = DetectEvents(t, steer, c);
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.error.find("rate"), std::string::npos);
}

// A yaw rate made of smooth bumps (all below 2 Hz, so the 6 Hz filter leaves them alone): a first
// lobe with the first steer, then in the reversed direction a first peak of 20 deg/s, a dip and a
// larger second bump (the global maximum, 30 deg/s), decaying to known values at COS + 1 and
// COS + 1.75 s. The ratios must be taken against the first peak.
double Bump(double t, double centre, double height, double width) {
  return height * std::exp(-0.5 * std::pow((t - centre) / width, 2));
}
double SyntheticYaw(double t) {
  const double cos = 2.928571;
  return -(-Bump(t, 1.45, 25.0, 0.12) + Bump(t, 2.0, 20.0, 0.15) + Bump(t, cos + 0.3, 30.0, 0.2) +
           6.0 * std::exp(-0.5 * std::pow((t - cos - 1.0) / 0.6, 2)) *
               (t > cos ? 1.0 : std::exp(-0.5 * std::pow((t - cos) / 0.3, 2))));
}

TEST(Fmvss126Criteria, RatiosAreTakenAgainstTheFirstPeakAfterTheReversal) {
  const Fmvss126Config c;
  Fmvss126Signals sig = SyntheticRun(-100.0, 0.0);  // left first: the reversed lobe is positive
  for (size_t i = 0; i < sig.t_s.size(); ++i) sig.yaw_rate_degps[i] = -SyntheticYaw(sig.t_s[i]);
  // Hand-computed expectations from the same function (dense search for the first peak).
  double peak = 0.0, t_peak = 0.0;
  for (double t = 1.72; t < 2.5; t += 1e-5) {
    const double v = -SyntheticYaw(t);
    if (v > peak) {
      peak = v;
      t_peak = t;
    }
  }
  const Fmvss126Figures f = EvaluateSineWithDwell(sig, 5.0, c);
  ASSERT_TRUE(f.events.ok) << f.note;
  ASSERT_TRUE(f.peak.local);
  EXPECT_NEAR(f.peak.t_s, t_peak, 0.003);
  EXPECT_NEAR(f.peak.value, peak, 0.01);
  EXPECT_LT(f.peak.value, 25.0);  // not the 30 deg/s global maximum
  const double r1 = -SyntheticYaw(f.events.cos_s + 1.0) / peak;
  const double r2 = -SyntheticYaw(f.events.cos_s + 1.75) / peak;
  EXPECT_NEAR(f.ratio_1000, r1, 0.002);
  EXPECT_NEAR(f.ratio_1750, r2, 0.002);
  EXPECT_GT(f.ratio_1000, 0.29);  // about 6/20 = 30 %
  EXPECT_LT(f.ratio_1000, 0.35);
  EXPECT_TRUE(f.pass_1000);
  EXPECT_TRUE(f.pass_1750);
  // Against the global maximum the same run would read about 20 %: the definition matters.
  EXPECT_LT(-SyntheticYaw(f.events.cos_s + 1.0) / 30.0, 0.25);
}

TEST(Fmvss126Criteria, ARatioAboveThirtyFivePercentFails) {
  const Fmvss126Config c;
  Fmvss126Signals sig = SyntheticRun(100.0, 0.0);  // right first: reversed lobe negative
  for (size_t i = 0; i < sig.t_s.size(); ++i) {
    const double t = sig.t_s[i];
    // Peak 20 at 2.0 s, then 8 deg/s held from COS on: 40 % at both instants.
    const double plateau = t > 2.3 ? 8.0 : 8.0 * std::exp(-0.5 * std::pow((t - 2.3) / 0.1, 2));
    sig.yaw_rate_degps[i] = -(Bump(t, 2.0, 20.0, 0.15) + plateau);
  }
  const Fmvss126Figures f = EvaluateSineWithDwell(sig, 2.0, c);
  ASSERT_TRUE(f.events.ok);
  EXPECT_NEAR(f.ratio_1000, 8.0 / f.peak.value, 0.002);
  EXPECT_GT(f.ratio_1000, 0.35);
  EXPECT_FALSE(f.pass_1000);
  EXPECT_FALSE(f.pass_1750);
  EXPECT_FALSE(f.pass);
  EXPECT_FALSE(f.displacement_applies);
}

// A right-first run whose reversed-direction peak (about 20 deg/s at 2.0 s, negative yaw rate)
// is followed by a yaw rate swung through zero to `after` deg/s in the FIRST direction (positive),
// held from COS on. after = 20 reads r(COS+1) = -100 %.
Fmvss126Signals SwungThroughZero(double after, double peak = 20.0) {
  Fmvss126Signals sig = SyntheticRun(100.0, 0.0);
  for (size_t i = 0; i < sig.t_s.size(); ++i) {
    const double t = sig.t_s[i];
    const double swing = t > 2.6 ? 1.0 : std::exp(-0.5 * std::pow((t - 2.6) / 0.15, 2));
    sig.yaw_rate_degps[i] = -Bump(t, 2.0, peak, 0.15) + after * swing;
  }
  return sig;
}

// The signed ratio of -100 % passed the old "ratio <= 35 %" check; a yaw rate as large as the peak,
// the other way, is not stable.
TEST(Fmvss126Criteria, AYawRateSwungThroughZeroToMinusOneHundredPercentFails) {
  const Fmvss126Config c;
  const Fmvss126Figures f = EvaluateSineWithDwell(SwungThroughZero(20.0), 2.0, c);
  ASSERT_TRUE(f.events.ok) << f.note;
  ASSERT_TRUE(f.peak.found);
  EXPECT_NEAR(f.ratio_1000, -20.0 / f.peak.value, 0.002);
  EXPECT_LT(f.ratio_1000, -0.95);  // the signed ratio is kept in the record
  EXPECT_FALSE(f.pass_1000);
  EXPECT_FALSE(f.pass_1750);
  EXPECT_TRUE(f.pass_spin);
  EXPECT_FALSE(f.pass);
  SwdRun run;
  run.figures = f;
  EXPECT_NE(SwdFailureReason(run, c).find("|r(COS+1.000)| = 10"), std::string::npos)
      << SwdFailureReason(run, c);
  // A small swing the other way (-5 % at both instants) is within both limits and passes.
  const Fmvss126Figures small = EvaluateSineWithDwell(SwungThroughZero(1.0), 2.0, c);
  EXPECT_LT(small.ratio_1000, 0.0);
  EXPECT_GT(small.ratio_1000, -0.1);
  EXPECT_TRUE(small.pass) << small.note;
  run.figures = small;
  EXPECT_EQ(SwdFailureReason(run, c), "");
}

// A car spinning on in the direction of the first steer: a small reversed-direction blip
// (2 deg/s) and then 21.6 deg/s the first way, about -1082 %: the old check passed it.
TEST(Fmvss126Criteria, ACarSpinningOnInTheFirstDirectionFailsOnTheRatiosMagnitude) {
  const Fmvss126Config c;
  const Fmvss126Figures f = EvaluateSineWithDwell(SwungThroughZero(21.6, 2.0), 2.0, c);
  ASSERT_TRUE(f.events.ok) << f.note;
  ASSERT_TRUE(f.peak.found);
  EXPECT_LT(f.peak.value, 2.5);
  EXPECT_LT(f.ratio_1000, -8.0);
  EXPECT_FALSE(f.pass_1000);
  EXPECT_FALSE(f.pass_1750);
  EXPECT_FALSE(f.pass);
}

// The yaw rate never turns to the reversed direction: the filters' ripple leaves a "peak" of a few
// micro-deg/s, which is no response to take ratios against (min_peak_degps): a fail.
TEST(Fmvss126Criteria, NoYawRatePeakAfterTheReversalFails) {
  const Fmvss126Config c;
  Fmvss126Signals sig = SyntheticRun(100.0, 0.0);
  for (size_t i = 0; i < sig.t_s.size(); ++i)
    sig.yaw_rate_degps[i] = Bump(sig.t_s[i], 1.7, 20, 0.15);
  const Fmvss126Figures f = EvaluateSineWithDwell(sig, 2.0, c);
  ASSERT_TRUE(f.events.ok);
  EXPECT_LT(f.peak.found ? f.peak.value : 0.0, 1e-3);
  EXPECT_FALSE(f.pass_peak);
  EXPECT_FALSE(f.pass);
  SwdRun run;
  run.figures = f;
  EXPECT_NE(SwdFailureReason(run, c).find("no yaw-rate peak"), std::string::npos);
}

// Ratios within the limits (10 %) but the car spun: peak |beta| 0.87 rad fails the run, 14 deg
// passes it, and signals without a sideslip record fail because the spin cannot be checked.
TEST(Fmvss126Criteria, ASpunCarFailsWhateverItsRatios) {
  const Fmvss126Config c;
  Fmvss126Signals sig = SwungThroughZero(0.0);
  for (size_t i = 0; i < sig.t_s.size(); ++i) {
    const double t = sig.t_s[i];
    sig.yaw_rate_degps[i] +=
        -2.0 * (t > 2.6 ? 1.0 : std::exp(-0.5 * std::pow((t - 2.6) / 0.15, 2)));
  }
  for (double peak_beta : {0.87, 14.0 * kPi / 180.0}) {
    for (size_t i = 0; i < sig.t_s.size(); ++i)
      sig.beta_rad[i] = -Bump(sig.t_s[i], 3.0, peak_beta, 0.3);
    const Fmvss126Figures f = EvaluateSineWithDwell(sig, 2.0, c);
    ASSERT_TRUE(f.events.ok);
    EXPECT_NEAR(f.ratio_1000, 0.1, 0.01);
    EXPECT_TRUE(f.pass_1000);
    EXPECT_TRUE(f.pass_1750);
    EXPECT_NEAR(f.peak_abs_beta_rad, peak_beta, 1e-3);
    const bool spun = peak_beta > 15.0 * kPi / 180.0;
    EXPECT_EQ(f.pass_spin, !spun) << peak_beta;
    EXPECT_EQ(f.pass, !spun) << peak_beta;
    EXPECT_EQ(f.note.find("spun: peak |beta| = 49.8 deg") != std::string::npos, spun) << f.note;
  }
  sig.beta_rad.clear();
  const Fmvss126Figures f = EvaluateSineWithDwell(sig, 2.0, c);
  EXPECT_TRUE(f.pass_1000);
  EXPECT_FALSE(f.pass_spin);
  EXPECT_FALSE(f.pass);
  EXPECT_NE(f.note.find("no sideslip record"), std::string::npos) << f.note;
}

// ay = k (t - t_a) from t_a = 1 s (before BOS): v(BOS + T) and d(BOS + T) follow by hand,
// d = k (T^3 / 6 + (BOS - t_a) T^2 / 2), with T = 1.07 s.
TEST(Fmvss126Criteria, LateralDisplacementIsTheDoubleIntegralOfAyFromBos) {
  const Fmvss126Config c;
  for (double k : {4.0, 10.0}) {
    Fmvss126Signals sig = SyntheticRun(100.0, 0.0);
    for (size_t i = 0; i < sig.t_s.size(); ++i) {
      sig.ay_mps2[i] = sig.t_s[i] > 1.0 ? k * (sig.t_s[i] - 1.0) : 0.0;
      sig.yaw_rate_degps[i] = -Bump(sig.t_s[i], 2.0, 20.0, 0.15);
    }
    const Fmvss126Figures f = EvaluateSineWithDwell(sig, 5.0, c);
    ASSERT_TRUE(f.events.ok);
    const double T = 1.07, lead = f.events.bos_s - 1.0;
    const double expected = k * (T * T * T / 6.0 + lead * T * T / 2.0);
    EXPECT_NEAR(f.lateral_displacement_m, expected, 0.005) << k;
    EXPECT_TRUE(f.displacement_applies);
    EXPECT_EQ(f.pass_displacement, expected >= 1.83) << expected;
  }
}

TEST(Fmvss126Series, AmplitudesFollowTheStandardsSteps) {
  const Fmvss126Config c;
  // A = 20: 30, 40, ..., 270 deg (6.5A = 130 < 270): 25 amplitudes, the last 13.5A.
  std::vector<SwdAmplitude> a = SwdAmplitudes(20.0, c);
  ASSERT_EQ(a.size(), 25u);
  EXPECT_DOUBLE_EQ(a.front().amplitude_deg, 30.0);
  EXPECT_DOUBLE_EQ(a.back().amplitude_deg, 270.0);
  EXPECT_DOUBLE_EQ(a.back().multiple, 13.5);
  // A = 19.9: 29.85 ... 268.65 (13.5A), then the final run at 270 deg.
  a = SwdAmplitudes(19.9, c);
  EXPECT_NEAR(a[a.size() - 2].amplitude_deg, 268.65, 1e-9);
  EXPECT_DOUBLE_EQ(a.back().amplitude_deg, 270.0);
  // A = 45: 6.5A = 292.5 > 270 and <= 300: up to 6.5A.
  a = SwdAmplitudes(45.0, c);
  ASSERT_EQ(a.size(), 11u);
  EXPECT_DOUBLE_EQ(a.back().amplitude_deg, 292.5);
  // A = 50: 6.5A = 325 > 300: the final run is 300 deg (= 6A).
  a = SwdAmplitudes(50.0, c);
  EXPECT_DOUBLE_EQ(a.back().amplitude_deg, 300.0);
  EXPECT_DOUBLE_EQ(a.back().multiple, 6.0);
  EXPECT_TRUE(SwdAmplitudes(NAN, c).empty());
}

// A car whose ay is exactly 0.15 (m/s^2)/deg of steering: A = 0.3 g / 0.15 = 19.62 -> 19.6 deg.
TEST(Fmvss126Sis, AFromTheRegressionOfAyOnSteering) {
  const Fmvss126Config c;
  Fmvss126Signals sig;
  std::vector<double> vx;
  for (double t : Times(0.005, 8.0)) {
    const double steer = t > c.sis_start_s ? -13.5 * (t - c.sis_start_s) : 0.0;
    sig.t_s.push_back(t);
    sig.steer_sw_deg.push_back(steer);
    sig.ay_mps2.push_back(0.15 * steer);
    sig.yaw_rate_degps.push_back(0.0);
    vx.push_back(80.0 / 3.6);
  }
  const SisFigures f = EvaluateSlowlyIncreasingSteer(sig, c, 9.81, vx);
  ASSERT_TRUE(f.ok) << f.error;
  EXPECT_EQ(f.direction, -1);
  EXPECT_NEAR(f.fit.slope, 0.15, 1e-4);
  EXPECT_NEAR(f.fit.intercept, 0.0, 1e-3);
  EXPECT_NEAR(f.a_deg, 19.6, 1e-9);
  EXPECT_NEAR(f.min_speed_kmh, 80.0, 1e-9);
}

// The simulated paper car at the smallest amplitude: both directions give the same figures (the
// car is symmetric), the steering timing is the profile's, and the run passes.
TEST(Fmvss126Run, SmallestAmplitudeIsSymmetricAndPasses) {
  const Fmvss126Config c;
  const ControllerSpec none = LoadControllerSpec("none");
  const SwdRun left = RunSineWithDwell(Base(), none, 1.5, 30.0, -1, c, false);
  const SwdRun right = RunSineWithDwell(Base(), none, 1.5, 30.0, 1, c, false);
  ASSERT_EQ(left.status, RunStatus::kCompleted);
  ASSERT_TRUE(left.figures.events.ok);
  EXPECT_EQ(left.figures.events.direction, -1);
  EXPECT_EQ(right.figures.events.direction, 1);
  EXPECT_NEAR(left.figures.ratio_1000, right.figures.ratio_1000, 1e-6);
  EXPECT_NEAR(left.figures.lateral_displacement_m, right.figures.lateral_displacement_m, 1e-6);
  EXPECT_NEAR(left.figures.events.cos_s, 2.9286, 0.02);
  EXPECT_TRUE(left.figures.pass);
  EXPECT_GT(left.figures.lateral_displacement_m, 0.5);
  // The ground-frame Y displacement agrees with the double integral to a few centimetres here.
  EXPECT_NEAR(left.figures.ground_lateral_displacement_m, left.figures.lateral_displacement_m,
              0.05);
}

// The simulated uncontrolled car at 11A (219 deg) spins (peak |beta| about 70 deg) but stays
// above the stop speed to the end: the run completes and fails on the spin check, with the peak
// from the simulator's metrics (every plant step), which is never below the trace's.
TEST(Fmvss126Run, ASimulatedSpinFailsTheRunOnPeakSideslip) {
  const Fmvss126Config c;
  const ControllerSpec none = LoadControllerSpec("none");
  const SwdRun r = RunSineWithDwell(Base(), none, 11.0, 218.9, -1, c, true);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
  EXPECT_TRUE(r.metrics.spun);
  EXPECT_DOUBLE_EQ(r.figures.peak_abs_beta_rad, r.metrics.peak_abs_beta_rad);
  double trace_peak = 0.0;
  for (const TraceRow& row : r.trace) trace_peak = std::max(trace_peak, std::abs(row.beta_rad));
  EXPECT_GE(r.figures.peak_abs_beta_rad, trace_peak);
  EXPECT_GT(r.figures.peak_abs_beta_rad, 15.0 * kPi / 180.0);
  EXPECT_FALSE(r.figures.pass_spin);
  EXPECT_FALSE(r.figures.pass);
  EXPECT_NE(SwdFailureReason(r, c).find("spun: peak |beta|"), std::string::npos)
      << SwdFailureReason(r, c);
  // The smallest amplitude does not spin.
  const SwdRun small = RunSineWithDwell(Base(), none, 1.5, 30.0, -1, c, false);
  EXPECT_TRUE(small.figures.pass_spin);
  EXPECT_LT(small.figures.peak_abs_beta_rad, 3.0 * kPi / 180.0);
}

// Compliance: A known and every run of the series, both ways, passes. The first failure is named in
// the series' order (amplitude, then left before right), a missing run counts, and an unknown A
// is not compliant.
Fmvss126Result AllPassing(double a_deg) {
  Fmvss126Result res;
  res.controller = "x";
  res.a_deg = a_deg;
  for (const SwdAmplitude& a : SwdAmplitudes(a_deg, res.config)) {
    for (int direction : {-1, 1}) {
      SwdRun r;
      r.direction = direction;
      r.multiple = a.multiple;
      r.amplitude_deg = a.amplitude_deg;
      r.figures.events.ok = true;
      r.figures.pass = r.figures.pass_peak = r.figures.pass_1000 = r.figures.pass_1750 = true;
      r.figures.pass_displacement = r.figures.pass_spin = true;
      res.runs.push_back(r);
    }
  }
  return res;
}

TEST(Fmvss126Compliance, EveryRunOfTheSeriesBothWaysMustExistAndPass) {
  Fmvss126Result res = AllPassing(20.0);
  ASSERT_EQ(res.runs.size(), 50u);  // 30 ... 270 deg: 25 amplitudes
  EXPECT_TRUE(res.compliant());
  EXPECT_FALSE(res.first_failure().any);
  EXPECT_EQ(Fmvss126VerdictText(res), "COMPLIANT");
  EXPECT_NE(Fmvss126RunsMarkdown(res, res.config).find("Verdict: **COMPLIANT**"),
            std::string::npos);

  // Two failures: 7A right and the final 270 deg left; the first in the series' order is 7A right.
  Fmvss126Result two = res;
  for (SwdRun& r : two.runs) {
    if ((r.multiple == 7.0 && r.direction == 1) || (r.amplitude_deg == 270.0 && r.direction < 0)) {
      r.figures.pass = r.figures.pass_1000 = false;
      r.figures.ratio_1000 = 0.65;
    }
  }
  EXPECT_EQ(two.passed(), 48);
  EXPECT_FALSE(two.compliant());
  const Fmvss126Failure f = two.first_failure();
  EXPECT_TRUE(f.any);
  EXPECT_EQ(f.direction, 1);
  EXPECT_DOUBLE_EQ(f.multiple, 7.0);
  EXPECT_DOUBLE_EQ(f.amplitude_deg, 140.0);
  EXPECT_EQ(f.reason, "|r(COS+1.000)| = 65.0 % > 35 %");
  EXPECT_NE(Fmvss126VerdictText(two).find("NOT COMPLIANT (first failure: 7.00A right, 140.0 deg"),
            std::string::npos)
      << Fmvss126VerdictText(two);

  // The series stopped at 6.5A (130 deg): all 22 runs pass, but 7A ... 270 deg are missing.
  Fmvss126Result partial = res;
  partial.runs.resize(22);
  EXPECT_EQ(partial.failed(), 0);
  EXPECT_FALSE(partial.compliant());
  EXPECT_DOUBLE_EQ(partial.first_failure().multiple, 7.0);
  EXPECT_EQ(partial.first_failure().direction, -1);
  EXPECT_EQ(partial.first_failure().reason, "run missing");

  // A run that ended early fails even if its figures passed.
  Fmvss126Result stopped = res;
  stopped.runs[3].status = RunStatus::kSpun;
  EXPECT_FALSE(stopped.compliant());
  EXPECT_DOUBLE_EQ(stopped.first_failure().multiple, 2.0);

  // No A: no series, not compliant.
  Fmvss126Result no_a = res;
  no_a.a_deg = NAN;
  no_a.error = "slowly increasing steer left: too few samples";
  EXPECT_FALSE(no_a.compliant());
  EXPECT_EQ(no_a.first_failure().direction, 0);
  EXPECT_NE(no_a.first_failure().reason.find("A not determined"), std::string::npos);

  // With 6.5A above 270 deg (A = 45: up to 292.5 deg) the series is 1.5A ... 6.5A.
  EXPECT_TRUE(AllPassing(45.0).compliant());
  EXPECT_EQ(AllPassing(45.0).runs.size(), 22u);
}

}  // namespace
}  // namespace yawlab
