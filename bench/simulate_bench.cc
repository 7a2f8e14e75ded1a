// Speed of the plant: one 8 s open-loop jturn_slippery run (1 ms RK4, the shipped scenario file),
// one RK4 step, and one evaluation of the right-hand side alone. Run with
//   make bench   (or build/bench/yawlab_bench --benchmark_repetitions=10)
// and quote medians; BM_Derivative is the baseline the others are ratios of.
#include <benchmark/benchmark.h>

#include "control/simulator.h"
#include "model/dynamics.h"
#include "model/integrator.h"
#include "model/io/scenario_io.h"

namespace yawlab {
namespace {

const Scenario& JTurnSlippery() {
  static const Scenario s = LoadScenario(YAWLAB_DATA_DIR "/scenarios/jturn_slippery.json");
  return s;
}

// A mid-turn state of jturn_slippery (t = 2 s of the uncontrolled run), so every branch that the
// run takes is exercised.
Stated MidTurnState() {
  Scenario s = JTurnSlippery();
  s.duration_s = 2.0;
  SimulationOptions o;
  o.record_trace = false;
  return Simulate(s, nullptr, o).final_state;
}

void BM_Derivative(benchmark::State& state) {
  const VehicleParamsd p = JTurnSlippery().Plant();
  Stated x = MidTurnState();
  Inputd u;
  u.delta_rw_rad = 80.0 / 20.0 * 3.14159265358979 / 180.0;
  u.mu = {0.4, 0.4, 0.4, 0.4};
  Stated d;
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    Derivative(x, u, p, &d);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_Derivative);

void BM_Rk4Step(benchmark::State& state) {
  const VehicleParamsd p = JTurnSlippery().Plant();
  const Stated x0 = MidTurnState();
  Inputd u;
  u.delta_rw_rad = 80.0 / 20.0 * 3.14159265358979 / 180.0;
  u.mu = {0.4, 0.4, 0.4, 0.4};
  const auto f = [&](double, const Stated& s, Stated* d) { Derivative(s, u, p, d); };
  for (auto _ : state) {
    Stated x = x0;
    benchmark::DoNotOptimize(x);
    Rk4Step(f, 2.0, 1e-3, &x);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_Rk4Step);

// The whole 8 s run as `yawlab simulate` does it in-process (trace recorded at 10 ms, metrics).
void BM_OpenLoopJTurnSlippery(benchmark::State& state) {
  const Scenario& s = JTurnSlippery();
  SimulationOptions o;
  o.record_trace = state.range(0) != 0;
  for (auto _ : state) {
    SimulationResult r = Simulate(s, nullptr, o);
    benchmark::DoNotOptimize(r.metrics.peak_abs_beta_rad);
  }
  state.counters["steps"] = s.duration_s / s.dt_s;
}
BENCHMARK(BM_OpenLoopJTurnSlippery)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace yawlab
