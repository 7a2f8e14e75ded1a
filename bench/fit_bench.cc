// Speed of the model fit (tuning/fit.h): the acceptance fit of docs/fit.md, in process. Cornering
// stiffness, friction and yaw inertia from the shipped 8 s near-limit chirp
// (data/traces/chirp_20mps_limit.csv, 801 rows at 10 ms, RK4 at 1 ms), starting from Table 1
// (data/vehicles/paper_sedan.json). Must stay <= 2 s wall on two cores in a Release build. Run
//   build/bench/yawlab_bench --benchmark_filter=Fit --benchmark_repetitions=5
// BM_FitChirp is the default (one segment per started 8 s: single shooting here); the argument of
// BM_FitChirpSegments is the number of multiple-shooting segments (run on Ceres' threads).
#include <benchmark/benchmark.h>

#include <string>

#include "model/io/vehicle_io.h"
#include "tests/tuning/av21_fit_options.h"
#include "tests/tuning/av21_peer.h"
#include "tuning/fit.h"

namespace yawlab {
namespace {

const FitTrace& ChirpTrace() {
  static const FitTrace trace = LoadFitTrace(YAWLAB_DATA_DIR "/traces/chirp_20mps_limit.csv");
  return trace;
}

const VehicleParamsd& PaperSedan() {
  static const VehicleParamsd vehicle = LoadVehicle(YAWLAB_DATA_DIR "/vehicles/paper_sedan.json");
  return vehicle;
}

void RunFit(benchmark::State& state, int segments) {
  FitOptions options;
  options.free = {"cornering_stiffness_N_per_rad", "friction_coefficient", "yaw_inertia_kgm2"};
  options.segments = segments;
  FitResult result;
  for (auto _ : state) {
    result = FitVehicle({ChirpTrace()}, PaperSedan(), options);
    benchmark::DoNotOptimize(result.final_cost);
  }
  state.counters["iterations"] = result.iterations;
  state.counters["converged"] = result.converged ? 1 : 0;
  // Relative errors against the truth (36000 N/rad, 0.8, 2750 kg*m^2), in percent.
  state.counters["C_err_pct"] = 100.0 * (result.parameters[0].estimate / 36000.0 - 1.0);
  state.counters["mu_err_pct"] = 100.0 * (result.parameters[1].estimate / 0.8 - 1.0);
  state.counters["Izz_err_pct"] = 100.0 * (result.parameters[2].estimate / 2750.0 - 1.0);
}

void BM_FitChirp(benchmark::State& state) { RunFit(state, 0); }
BENCHMARK(BM_FitChirp)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FitChirpSegments(benchmark::State& state) {
  RunFit(state, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_FitChirpSegments)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

// The AV-21 worked example (docs/fit.md): one 60 s window at 25 Hz, the axles' stiffnesses and the
// steering delay free, 10 ms steps (issue target: <= 5 s wall on two cores). Argument 0:
// putnam_30_90s, 1: putnam_300_360s, 2: its 22.5-52.5 s piece (time re-based), the slowest fit of
// docs/fit.md's pieces before the first segment's fast states started relaxed (50 iterations).
void BM_FitAv21(benchmark::State& state) {
  static const VehicleParamsd car = LoadVehicle(YAWLAB_DATA_DIR "/vehicles/av21.json");
  FitTrace trace =
      LoadFitTrace(std::string(YAWLAB_DATA_DIR "/traces/av21/") +
                   (state.range(0) == 0 ? "putnam_30_90s" : "putnam_300_360s") + ".csv");
  if (state.range(0) == 2) trace = PieceOf(trace, 563, 750);  // rows at 25 Hz: 22.5 s, 30 s
  const FitOptions options = Av21FitOptions();
  FitResult result;
  for (auto _ : state) {
    result = FitVehicle({trace}, car, options);
    benchmark::DoNotOptimize(result.final_cost);
  }
  state.counters["iterations"] = result.iterations;
  state.counters["converged"] = result.converged ? 1 : 0;
}
BENCHMARK(BM_FitAv21)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace yawlab
