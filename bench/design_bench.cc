// Speed of one standards evaluation (tuning/standards_evaluation.h) of data/tune/standards.json
// with msmc_default: the full one (SIS for A, the whole FMVSS 126 series both ways, four ISO 3888
// speed searches, ISO 7401, the paper's three scenarios on eight corners), and the search's
// (critical FMVSS runs, ISO 3888 at the limit speed and 2 km/h above), on one thread and on two.
// The uncontrolled car's figures are computed once, outside the timing.
#include <benchmark/benchmark.h>

#include "control/io/controller_io.h"
#include "tuning/design_spec.h"
#include "tuning/standards_evaluation.h"

namespace yawlab {
namespace {

void BM_StandardsEvaluation(benchmark::State& state, bool full) {
  const DesignSpec spec = LoadDesignSpec(YAWLAB_DATA_DIR "/tune/standards.json", YAWLAB_DATA_DIR);
  StandardsEvaluator evaluator(spec, static_cast<int>(state.range(0)));
  evaluator.ComputeUncontrolled();
  const ControllerSpec controller =
      LoadControllerSpec(YAWLAB_DATA_DIR "/controllers/msmc_default.json");
  // The search evaluation runs the critical set that a full one picks.
  evaluator.Verify(controller, TunePoint());
  for (auto _ : state) {
    const StandardsFigures f =
        full ? evaluator.EvaluateFull(controller) : evaluator.EvaluateSearch(controller);
    benchmark::DoNotOptimize(f.cost.total);
  }
}
void BM_StandardsEvaluationFull(benchmark::State& state) { BM_StandardsEvaluation(state, true); }
void BM_StandardsEvaluationSearch(benchmark::State& state) { BM_StandardsEvaluation(state, false); }
BENCHMARK(BM_StandardsEvaluationFull)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_StandardsEvaluationSearch)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace yawlab
