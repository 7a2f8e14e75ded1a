// The AV-21 worked example (docs/fit.md): yawlab fit on the two shipped windows of a real race-car
// log (data/traces/av21/, GPL-3.0), against a peer run in the same test: a linear bicycle model
// with separate front and rear axle stiffness and the yaw inertia, fitted by Ceres to the same
// yaw rate (tests/tuning/av21_peer.h). Issue #10's acceptance: yawlab's yaw-rate NRMSE is no worse
// than the peer's on each window, with a plausible yaw inertia (here held at 1000 kg*m^2: the data
// do not determine it, docs/fit.md). The fit's speed is timed by bench/fit_bench.cc (BM_FitAv21).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "model/io/vehicle_io.h"
#include "tests/tuning/av21_fit_options.h"
#include "tests/tuning/av21_peer.h"
#include "tuning/fit.h"

namespace yawlab {
namespace {

const std::string kDataDir = YAWLAB_DATA_DIR;
const char* const kWindows[] = {"putnam_30_90s", "putnam_300_360s"};

// The fit frees the axles' stiffnesses and the steering delay, with the friction of racing slicks
// (Av21FitOptions) and Iz held at the vehicle file's 1000 kg*m^2.
TEST(Av21, YawlabFitIsNoWorseThanTheLinearBicyclePeerOnEachWindow) {
  const VehicleParamsd start = LoadVehicle(kDataDir + "/vehicles/av21.json");
  for (const char* window : kWindows) {
    const FitTrace trace = LoadFitTrace(kDataDir + "/traces/av21/" + window + ".csv");
    const PeerFit peer = FitPeer(trace, start);
    const FitResult r = FitVehicle({trace}, start, Av21FitOptions());
    ASSERT_TRUE(r.ok) << window;
    double nrmse = NAN;
    for (const FitChannelReport& c : r.channels) {
      if (c.channel == FitChannel::kYawRate) nrmse = c.after.nrmse;
    }
    std::printf(
        "%s: yawlab NRMSE %.5f; peer NRMSE %.5f (Cf %.0f, Cr %.0f N/rad per axle, Iz %.0f)\n",
        window, nrmse, peer.nrmse, peer.cf_axle, peer.cr_axle, peer.iz);
    // No tolerance: the same yaw-rate samples, the same measure.
    EXPECT_LE(nrmse, peer.nrmse) << window;
    EXPECT_TRUE(r.gate_passed) << window << ": " << r.gate_failures.front();
    EXPECT_DOUBLE_EQ(r.vehicle.yaw_inertia_kgm2, start.yaw_inertia_kgm2) << window;
  }
}

}  // namespace
}  // namespace yawlab
