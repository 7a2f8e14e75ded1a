// Speed of one tuning evaluation: the three paper scenarios on the eight corners of
// data/uncertainty/paper_corners.json (24 closed-loop runs of msmc_paper_tuned), on one thread and
// on two. 1000 of these are a `yawlab tune` run.
#include <benchmark/benchmark.h>

#include "control/io/controller_io.h"
#include "sim/io/scenario_io.h"
#include "tuning/cost.h"

namespace yawlab {
namespace {

void BM_TuneEvaluationPaperScenariosEightCorners(benchmark::State& state) {
  std::vector<Scenario> scenarios;
  for (const char* name : {"dlc_gravel", "jturn_slippery", "jturn_ice_entry"}) {
    scenarios.push_back(
        LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/" + name + ".json"));
  }
  const CostFunction cost(scenarios,
                          LoadUncertaintySet(YAWLAB_DATA_DIR "/uncertainty/paper_corners.json"),
                          CostWeights(), static_cast<int>(state.range(0)));
  const ControllerSpec spec =
      LoadControllerSpec(YAWLAB_DATA_DIR "/controllers/msmc_paper_tuned.json");
  for (auto _ : state) {
    const CostTerms c = cost.Evaluate(spec);
    benchmark::DoNotOptimize(c.total);
  }
  state.counters["runs"] = cost.runs_per_evaluation();
}
BENCHMARK(BM_TuneEvaluationPaperScenariosEightCorners)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace yawlab
