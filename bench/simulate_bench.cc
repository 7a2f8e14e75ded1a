// Speed of the plant: one 8 s open-loop jturn_slippery run (1 ms RK4, the shipped scenario file),
// one RK4 step, and one evaluation of the right-hand side alone. Run with
//   make bench   (or build/bench/yawlab_bench --benchmark_repetitions=10)
// and quote medians; BM_Derivative is the baseline the others are ratios of.
#include <benchmark/benchmark.h>

#include "cli/simulation_run.h"
#include "control/io/controller_io.h"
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

// The same run closed loop with the shipped default MSMC (observer, slip controller) at 1 ms.
void BM_ClosedLoopJTurnSlipperyMsmcDefault(benchmark::State& state) {
  const Scenario& s = JTurnSlippery();
  const ControllerSpec spec = LoadControllerSpec(YAWLAB_DATA_DIR "/controllers/msmc_default.json");
  SimulationOptions o;
  o.record_trace = true;
  o.actuator_limits = spec.limits;
  for (auto _ : state) {
    const std::unique_ptr<Controller> c = MakeController(spec);
    SimulationResult r = Simulate(s, c.get(), o);
    benchmark::DoNotOptimize(r.metrics.peak_abs_beta_rad);
  }
}
BENCHMARK(BM_ClosedLoopJTurnSlipperyMsmcDefault)->Unit(benchmark::kMillisecond);

// The same closed-loop run from its files, as `yawlab simulate` and yawlab.simulate run it
// (cli/simulation_run.h: scenario, vehicle and controller files read every time), without writing
// anything. bench/python_simulate_bench.py compares yawlab.simulate with this and the one above.
void BM_SimulateFilesJTurnSlipperyMsmcDefault(benchmark::State& state) {
  for (auto _ : state) {
    const cli::SimulationRun run =
        cli::RunSimulationFiles(YAWLAB_DATA_DIR "/scenarios/jturn_slippery.json",
                                YAWLAB_DATA_DIR "/controllers/msmc_default.json", std::nullopt);
    benchmark::DoNotOptimize(run.result.metrics.peak_abs_beta_rad);
  }
}
BENCHMARK(BM_SimulateFilesJTurnSlipperyMsmcDefault)->Unit(benchmark::kMillisecond);

// The controller alone: 8000 samples of the default MSMC on the measurements of the closed-loop
// run (recorded once), so its share of the closed-loop time can be stated.
void BM_MsmcDefaultControllerSteps(benchmark::State& state) {
  const Scenario& s = JTurnSlippery();
  const ControllerSpec spec = LoadControllerSpec(YAWLAB_DATA_DIR "/controllers/msmc_default.json");
  // Record the measurements the controller saw.
  class Recorder final : public Controller {
   public:
    explicit Recorder(std::unique_ptr<Controller> inner) : inner_(std::move(inner)) {}
    std::string Name() const override { return "recorder"; }
    void Reset(const VehicleParamsd& nominal) override { inner_->Reset(nominal); }
    ActuatorCommand Step(const Measurement& m, double dt, ControllerDiagnostics* d) override {
      seen.push_back(m);
      return inner_->Step(m, dt, d);
    }
    void Applied(const ActuatorCommand& a) override { inner_->Applied(a); }
    std::vector<Measurement> seen;

   private:
    std::unique_ptr<Controller> inner_;
  };
  Recorder recorder(MakeController(spec));
  SimulationOptions o;
  o.actuator_limits = spec.limits;
  Simulate(s, &recorder, o);
  for (auto _ : state) {
    const std::unique_ptr<Controller> c = MakeController(spec);
    c->Reset(s);
    ControllerDiagnostics d;
    for (const Measurement& m : recorder.seen) {
      benchmark::DoNotOptimize(c->Step(m, s.controller_dt_s, &d));
    }
  }
}
BENCHMARK(BM_MsmcDefaultControllerSteps)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace yawlab
