#include "validation/montecarlo.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "model/io/errors.h"
#include "sim/simulator.h"
#include "tuning/parallel_map.h"

namespace yawlab {
namespace {

SampleStatus FromRunStatus(RunStatus status) {
  switch (status) {
    case RunStatus::kCompleted:
      return SampleStatus::kCompleted;
    case RunStatus::kStopped:
      return SampleStatus::kStopped;
    case RunStatus::kDiverged:
      return SampleStatus::kDiverged;
    case RunStatus::kSpun:
      return SampleStatus::kSpun;
  }
  return SampleStatus::kError;
}

std::string Duration(double s) {
  if (s < 60.0) return fmt::format("{:.0f} s", s);
  if (s < 3600.0) {
    return fmt::format("{} min {:02d} s", static_cast<int>(s / 60.0), static_cast<int>(s) % 60);
  }
  return fmt::format("{} h {:02d} min", static_cast<int>(s / 3600.0),
                     static_cast<int>(s / 60.0) % 60);
}

// Prints "montecarlo: DONE/N samples (P %), T elapsed, ETA E" at most every second (and at the
// end) on the root rank.
class Progress {
 public:
  Progress(bool on, std::uint64_t total) : on_(on && Ranks::root()), total_(total) {}
  void Update(std::uint64_t done, bool last) {
    if (!on_) return;
    const double t = std::chrono::duration<double>(Clock::now() - start_).count();
    if (!last && (t - printed_ < 1.0 || done == total_)) return;
    printed_ = t;
    const double eta = done > 0 ? t * static_cast<double>(total_ - done) / done : 0.0;
    fmt::print(stderr, "montecarlo: {}/{} samples ({:.1f} %), {} elapsed{}{}\n", done, total_,
               100.0 * static_cast<double>(done) / static_cast<double>(total_), Duration(t),
               last ? "" : ", ETA ", last ? std::string() : Duration(eta));
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool on_;
  std::uint64_t total_;
  Clock::time_point start_ = Clock::now();
  double printed_ = 0.0;
};

}  // namespace

const char* SampleStatusName(SampleStatus status) {
  switch (status) {
    case SampleStatus::kCompleted:
      return "completed";
    case SampleStatus::kStopped:
      return "stopped";
    case SampleStatus::kDiverged:
      return "diverged";
    case SampleStatus::kSpun:
      return "spun";
    case SampleStatus::kInvalid:
      return "invalid";
    case SampleStatus::kError:
      return "error";
  }
  return "?";
}

bool IsScored(SampleStatus status) {
  return status == SampleStatus::kCompleted || status == SampleStatus::kStopped ||
         status == SampleStatus::kSpun;
}

MonteCarloSample RunSample(const MonteCarloOptions& options, std::uint64_t index) {
  MonteCarloSample sample;
  sample.ran = true;
  sample.drawn = DrawSample(options.uncertainty.distributions, options.seed, index);
  SimulationOptions sim;
  sim.record_trace = false;
  sim.actuator_limits = options.controller.limits;
  for (const Scenario& base : options.scenarios) {
    SampleRun run;
    try {
      const Scenario scenario = ApplySample(base, options.uncertainty.distributions, sample.drawn);
      const std::unique_ptr<Controller> controller = MakeController(options.controller);
      const SimulationResult r = Simulate(scenario, controller.get(), sim);
      run.status = FromRunStatus(r.status);
      run.message = r.message;
      run.metrics = r.metrics;
    } catch (const InputError& e) {
      run.status = SampleStatus::kInvalid;
      run.message = e.what();
    } catch (const std::exception& e) {
      run.status = SampleStatus::kError;
      run.message = e.what();
    }
    sample.runs.push_back(std::move(run));
  }
  return sample;
}

MonteCarloResult RunMonteCarlo(const MonteCarloOptions& options) {
  if (options.uncertainty.distributions.empty()) {
    throw InputError(options.uncertainty.file + ": key 'distributions': none to sample");
  }
  MonteCarloResult result;
  result.samples.resize(Ranks::root() ? options.samples : 0);
  // Batches: progress, and a Ctrl-C is seen by every rank at the same batch boundary. Within a
  // batch, a run that sees the interrupt skips its sample (left `ran` = false).
  // 32 samples a worker: about 0.2 s of work on this machine, so that the wait at each gather for
  // the slowest worker stays a small share.
  const std::uint64_t batch =
      std::max<std::uint64_t>(128, 32ull * static_cast<std::uint64_t>(Ranks::size()) *
                                       static_cast<std::uint64_t>(std::max(1, options.jobs)));
  const auto interrupted = [&] {
    return options.interrupt != nullptr && options.interrupt->load();
  };
  Progress progress(options.progress, options.samples);
  for (std::uint64_t first = 0; first < options.samples; first += batch) {
    const std::uint64_t n = std::min(batch, options.samples - first);
    std::vector<MonteCarloSample> slots(n);
    ParallelMap(options.jobs, &slots, [&](size_t k) {
      return interrupted() ? MonteCarloSample() : RunSample(options, first + k);
    });
    for (std::uint64_t k = 0; k < n; ++k) {
      result.finished += slots[k].ran ? 1 : 0;
      for (const SampleRun& r : slots[k].runs) {
        result.any_fault = result.any_fault || !IsScored(r.status);
      }
      // Only the root writes: the other ranks keep no samples (a million of them are a GB).
      if (Ranks::root()) result.samples[first + k] = std::move(slots[k]);
    }
    progress.Update(result.finished, false);
    if (AnyRank(interrupted())) {
      result.interrupted = true;
      break;
    }
  }
  progress.Update(result.finished, true);
  if (Ranks::root()) WriteMonteCarloOutputs(options, &result);
  return result;
}

}  // namespace yawlab
