// The AV-21 worked example (docs/fit.md): yawlab fit on the two shipped windows of a real race-car
// log (data/traces/av21/, GPL-3.0), against a peer run in the same test: a linear bicycle model
// with separate front and rear axle stiffness and the yaw inertia, fitted by Ceres to the same
// yaw rate (tests/tuning/av21_peer.h). Issue #10's acceptance: yawlab's yaw-rate NRMSE is no worse
// than the peer's on each window, with a plausible yaw inertia (here held at 600 kg*m^2: the data
// do not determine it, docs/fit.md). The fit's speed is timed by bench/fit_bench.cc (BM_FitAv21).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "model/io/vehicle_io.h"
#include "tests/tuning/av21_fit_options.h"
#include "tests/tuning/av21_peer.h"
#include "tuning/fit.h"

namespace yawlab {
namespace {

const std::string kDataDir = YAWLAB_DATA_DIR;
const char* const kWindows[] = {"putnam_30_90s", "putnam_300_360s"};

// The yaw-rate NRMSE of a fit after it (NaN if the fit has no yaw-rate channel).
double YawRateNrmse(const FitResult& r) {
  for (const FitChannelReport& c : r.channels) {
    if (c.channel == FitChannel::kYawRate) return c.after.nrmse;
  }
  return NAN;
}

// Fits yawlab and the peer to `trace` and expects yawlab's NRMSE no worse (no tolerance: the same
// yaw-rate samples, the same measure), with the yaw inertia held at the vehicle file's.
FitResult ExpectNoWorseThanThePeer(const FitTrace& trace, const VehicleParamsd& start,
                                   const std::string& label) {
  const PeerFit peer = FitPeer(trace, start);
  const FitResult r = FitVehicle({trace}, start, Av21FitOptions());
  EXPECT_TRUE(r.ok) << label;
  const double nrmse = YawRateNrmse(r);
  std::printf(
      "%s: yawlab NRMSE %.5f (Cf %.0f, Cr %.0f N/rad per tire, delay %.3f s, gate %s); peer NRMSE "
      "%.5f (Cf %.0f, Cr %.0f N/rad per axle, Iz %.0f)\n",
      label.c_str(), nrmse, r.vehicle.front_cornering_stiffness_N_per_rad,
      r.vehicle.rear_cornering_stiffness_N_per_rad, r.vehicle.steering_delay_s,
      r.gate_passed ? "passed" : "failed", peer.nrmse, peer.cf_axle, peer.cr_axle, peer.iz);
  EXPECT_LE(nrmse, peer.nrmse) << label;
  EXPECT_DOUBLE_EQ(r.vehicle.yaw_inertia_kgm2, start.yaw_inertia_kgm2) << label;
  return r;
}

// The fit frees the axles' stiffnesses and the steering delay, with the friction of racing slicks,
// the wheels rolling where the speed falls (Av21FitOptions) and Iz held at the vehicle file's
// 600 kg*m^2.
TEST(Av21, YawlabFitIsNoWorseThanTheLinearBicyclePeerOnEachWindow) {
  const VehicleParamsd start = LoadVehicle(kDataDir + "/vehicles/av21.json");
  for (const char* window : kWindows) {
    const FitTrace trace = LoadFitTrace(kDataDir + "/traces/av21/" + window + ".csv");
    const FitResult r = ExpectNoWorseThanThePeer(trace, start, window);
    EXPECT_TRUE(r.gate_passed) << window << ": " << r.gate_failures.front();
  }
}

// Windows that are not shipped: the 30 s pieces of each window starting at 0, 15, 22.5 and 30 s
// (rows cut here, time re-based), among them the six the first try failed on two of
// (docs/fit.md). The gate may refuse a piece's fit (on putnam_30_90s 30-60 s the steering delay
// is not determined); the NRMSE must still be no worse than the peer's, and the solver must
// converge within its 50 iterations (before the first segment's fast states started relaxed,
// putnam_300_360s 22.5-52.5 s and 30-60 s ran out of iterations: docs/fit.md, "Speed").
TEST(Av21, YawlabFitIsNoWorseThanTheLinearBicyclePeerOnThirtySecondPieces) {
  const VehicleParamsd start = LoadVehicle(kDataDir + "/vehicles/av21.json");
  for (const char* window : kWindows) {
    const FitTrace trace = LoadFitTrace(kDataDir + "/traces/av21/" + window + ".csv");
    const double rate_hz = (trace.t_s.size() - 1) / trace.duration_s();  // 25 Hz
    for (const double from_s : {0.0, 15.0, 22.5, 30.0}) {
      const FitTrace piece = PieceOf(trace, static_cast<size_t>(std::lround(from_s * rate_hz)),
                                     static_cast<size_t>(std::lround(30.0 * rate_hz)));
      char label[64];
      std::snprintf(label, sizeof label, "%s from %g s", window, from_s);
      const FitResult r = ExpectNoWorseThanThePeer(piece, start, label);
      EXPECT_TRUE(r.converged) << label << ": " << r.iterations << " iterations, " << r.termination;
    }
  }
}

}  // namespace
}  // namespace yawlab
