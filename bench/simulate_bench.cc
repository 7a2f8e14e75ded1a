// Speed of the plant: one 8 s open-loop jturn_slippery run (1 ms RK4, the shipped scenario file),
// one RK4 step, one evaluation of the right-hand side alone, and the whole `yawlab simulate`
// process against the same command in-process. Run with
//   make bench   (or build/bench/yawlab_bench --benchmark_repetitions=10)
// and quote medians; BM_Derivative is the baseline the others are ratios of.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <streambuf>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/simulation_run.h"
#include "control/io/controller_io.h"
#include "model/dynamics.h"
#include "model/integrator.h"
#include "sim/io/scenario_io.h"
#include "sim/simulator.h"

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

// The same run closed loop with msmc_paper_tuned (AFS, brakes, observer, slip controller), 1 ms.
void BM_ClosedLoopJTurnSlipperyMsmcPaperTuned(benchmark::State& state) {
  const Scenario& s = JTurnSlippery();
  const ControllerSpec spec =
      LoadControllerSpec(YAWLAB_DATA_DIR "/controllers/msmc_paper_tuned.json");
  SimulationOptions o;
  o.record_trace = true;
  o.actuator_limits = spec.limits;
  for (auto _ : state) {
    const std::unique_ptr<Controller> c = MakeController(spec);
    SimulationResult r = Simulate(s, c.get(), o);
    benchmark::DoNotOptimize(r.metrics.peak_abs_beta_rad);
  }
}
BENCHMARK(BM_ClosedLoopJTurnSlipperyMsmcPaperTuned)->Unit(benchmark::kMillisecond);

// The same closed-loop run from its files, as `yawlab simulate` and yawlab.simulate run it
// (cli/simulation_run.h: scenario, vehicle and controller files read every time), without writing
// anything. bench/python_simulate_bench.py compares yawlab.simulate with this and the one above.
void BM_SimulateFilesJTurnSlipperyMsmcPaperTuned(benchmark::State& state) {
  for (auto _ : state) {
    const cli::SimulationRun run =
        cli::RunSimulationFiles(YAWLAB_DATA_DIR "/scenarios/jturn_slippery.json",
                                YAWLAB_DATA_DIR "/controllers/msmc_paper_tuned.json", std::nullopt);
    benchmark::DoNotOptimize(run.result.metrics.peak_abs_beta_rad);
  }
}
BENCHMARK(BM_SimulateFilesJTurnSlipperyMsmcPaperTuned)->Unit(benchmark::kMillisecond);

// The controller alone: 8000 samples of msmc_paper_tuned on the measurements of the closed-loop
// run (recorded once), so its share of the closed-loop time can be stated.
void BM_MsmcPaperTunedControllerSteps(benchmark::State& state) {
  const Scenario& s = JTurnSlippery();
  const ControllerSpec spec =
      LoadControllerSpec(YAWLAB_DATA_DIR "/controllers/msmc_paper_tuned.json");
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
    c->Reset(s.vehicle);
    ControllerDiagnostics d;
    for (const Measurement& m : recorder.seen) {
      benchmark::DoNotOptimize(c->Step(m, s.controller_dt_s, &d));
    }
  }
}
BENCHMARK(BM_MsmcPaperTunedControllerSteps)->Unit(benchmark::kMillisecond);

// `yawlab simulate` of jturn_slippery closed loop (Arg controller: 0 msmc_default, the command's
// default, with its friction estimator; 1 msmc_paper_tuned), trace.csv and metrics.json written,
// three ways in each iteration: the run alone in-process (files read, nothing written:
// run_ms), the verb in-process (cli::RunVerb, output written, its printing discarded:
// in_process_ms) and the whole process (posix_spawn of the command, waited for: the benchmark's
// time). process_over_run and process_over_in_process are ratios of the sums, measured in the
// same loop. The output goes to a folder under /tmp (Arg 0, the disk's file system) or under
// /dev/shm (Arg 1, memory). docs/model.md, "Speed", has the figures and where the time goes.
class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return c; }
};

double Seconds(std::chrono::steady_clock::time_point from) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - from).count();
}

// Runs `args` (args[0] the program) with stdout on /dev/null; its exit code, -1 if it did not run.
int RunProcess(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  if (spawned != 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

// The files of the run and an output folder, from the Args {shm, controller}: the folder under /tmp
// (shm 0) or /dev/shm (shm 1), removed at the end; controller 0 msmc_default, 1 msmc_paper_tuned.
// Make is false if the folder cannot be made.
struct SimulateCommand {
  std::string dir, scenario = YAWLAB_DATA_DIR "/scenarios/jturn_slippery.json", controller;
  bool made = false;
  bool Make(const benchmark::State& state) {
    dir = std::string(state.range(0) == 0 ? "/tmp" : "/dev/shm") + "/yawlab_bench_XXXXXX";
    controller = YAWLAB_DATA_DIR "/controllers/msmc_default.json";
    if (state.range(1) != 0) {
      controller = YAWLAB_DATA_DIR "/controllers/msmc_paper_tuned.json";
    }
    made = mkdtemp(dir.data()) != nullptr;
    return made;
  }
  std::vector<std::string> Process() const {
    return {YAWLAB_BINARY,  "simulate", "--scenario", scenario,
            "--controller", controller, "--out",      dir + "/process"};
  }
  ~SimulateCommand() {
    std::error_code ignored;
    if (made) std::filesystem::remove_all(dir, ignored);
  }
};

void BM_SimulateProcessVsInProcess(benchmark::State& state) {
  SimulateCommand command;
  if (!command.Make(state)) {
    state.SkipWithError("cannot make an output folder");
    return;
  }
  const std::string& scenario = command.scenario;
  const std::string& controller = command.controller;
  const std::vector<std::string> verb_args = {"--scenario", scenario, "--controller",
                                              controller,   "--out",  command.dir + "/in_process"};
  const std::vector<std::string> process_args = command.Process();
  NullBuffer null;
  double run_s = 0.0, in_process_s = 0.0, process_s = 0.0;
  for (auto _ : state) {
    auto start = std::chrono::steady_clock::now();
    const cli::SimulationRun run = cli::RunSimulationFiles(scenario, controller, std::nullopt);
    benchmark::DoNotOptimize(run.result.metrics.peak_abs_beta_rad);
    run_s += Seconds(start);

    std::streambuf* const cout = std::cout.rdbuf(&null);
    start = std::chrono::steady_clock::now();
    const cli::VerbOutcome outcome = cli::RunVerb("simulate", verb_args);
    in_process_s += Seconds(start);
    std::cout.rdbuf(cout);

    start = std::chrono::steady_clock::now();
    const int code = RunProcess(process_args);
    const double process = Seconds(start);
    process_s += process;
    state.SetIterationTime(process);
    if (outcome.exit_code != 0 || code != 0) {
      state.SkipWithError("yawlab simulate failed");
      break;
    }
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["run_ms"] = 1e3 * run_s / n;
  state.counters["in_process_ms"] = 1e3 * in_process_s / n;
  state.counters["process_over_run"] = process_s / run_s;
  state.counters["process_over_in_process"] = process_s / in_process_s;
}
BENCHMARK(BM_SimulateProcessVsInProcess)
    ->ArgNames({"shm", "controller"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({1, 1})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// The same command spawned again and again with nothing between (Arg controller as above, output
// under /dev/shm), as a script that runs it repeatedly sees it. BM_SimulateProcessVsInProcess,
// which spawns it right after running the same simulation in-process, reads 0.3-0.5 ms more
// (docs/model.md, "Speed", has what else slows a spawn that follows other work).
void BM_SimulateProcessBackToBack(benchmark::State& state) {
  SimulateCommand command;
  if (!command.Make(state)) {
    state.SkipWithError("cannot make an output folder");
    return;
  }
  const std::vector<std::string> process_args = command.Process();
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const int code = RunProcess(process_args);
    state.SetIterationTime(Seconds(start));
    if (code != 0) {
      state.SkipWithError("yawlab simulate failed");
      break;
    }
  }
}
BENCHMARK(BM_SimulateProcessBackToBack)
    ->ArgNames({"shm", "controller"})
    ->Args({1, 0})
    ->Args({1, 1})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace yawlab
