// Speed of yawlab montecarlo's unit of work: one sample of data/uncertainty/paper_montecarlo.json
// on jturn_slippery with msmc_paper_tuned (draw, apply, 8 s closed-loop run without a trace), and a
// batch of 64 on one and on two threads (tuning/parallel_map.h). The whole command is timed in
// docs/montecarlo.md ("Speed").
#include <benchmark/benchmark.h>

#include "sim/io/scenario_io.h"
#include "tuning/parallel_map.h"
#include "validation/montecarlo.h"

namespace yawlab {
namespace {

const MonteCarloOptions& Options() {
  static const MonteCarloOptions options = [] {
    MonteCarloOptions o;
    o.controller = LoadControllerSpec(YAWLAB_DATA_DIR "/controllers/msmc_paper_tuned.json");
    o.scenarios = {LoadScenario(YAWLAB_DATA_DIR "/scenarios/jturn_slippery.json")};
    o.uncertainty = LoadUncertaintySet(YAWLAB_DATA_DIR "/uncertainty/paper_montecarlo.json", false);
    return o;
  }();
  return options;
}

void BM_MonteCarloSampleJTurnSlipperyMsmcPaperTuned(benchmark::State& state) {
  std::uint64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(RunSample(Options(), i++));
}
BENCHMARK(BM_MonteCarloSampleJTurnSlipperyMsmcPaperTuned)->Unit(benchmark::kMillisecond);

void BM_MonteCarloBatch64(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  for (auto _ : state) {
    std::vector<MonteCarloSample> samples(64);
    ParallelMap(jobs, &samples, [&](size_t k) { return RunSample(Options(), k); });
    benchmark::DoNotOptimize(samples);
  }
}
BENCHMARK(BM_MonteCarloBatch64)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace yawlab
