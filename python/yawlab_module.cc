// yawlab._core: the C++ half of the Python module (python/yawlab/__init__.py is the other half,
// docs/python.md the manual). It runs the command's own code in-process: `simulate` the function
// `yawlab simulate` runs (cli/simulation_run.h), the other verbs their command functions
// (cli/commands.h) with an argv. The GIL is released while C++ runs; Ctrl-C during a verb sets the
// interrupt flag tune and fit poll (cli/interrupt.h), and KeyboardInterrupt is raised afterwards.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdlib>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "cli/commands.h"
#include "cli/interrupt.h"
#include "cli/simulation_run.h"
#include "model/io/errors.h"
#include "sim/io/run_outputs.h"

namespace py = pybind11;

namespace yawlab::python {
namespace {

// An outcome with an error becomes the exception the Python side raises: InputError (a ValueError)
// for what the command reports as bad usage or input, RuntimeError for any other failure.
void RaiseIfFailed(const cli::VerbOutcome& outcome) {
  switch (outcome.error) {
    case cli::VerbOutcome::Error::kNone:
      return;
    case cli::VerbOutcome::Error::kBadInput:
      throw InputError(outcome.message);
    case cli::VerbOutcome::Error::kOther:
    case cli::VerbOutcome::Error::kRankFailure:
      throw std::runtime_error(outcome.message);
  }
}

// A signal Python's own handler saw (e.g. SIGINT before or after a verb's scope) is raised now.
void CheckPythonSignals() {
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

// `yawlab simulate` without its files: the run, with the GIL released.
cli::SimulationRun RunSimulation(const std::optional<std::string>& scenario,
                                 const std::string& controller,
                                 const std::optional<std::string>& vehicle) {
  std::optional<cli::SimulationRun> run;
  cli::VerbOutcome outcome;
  {
    py::gil_scoped_release release;
    outcome = cli::RunAsVerb("simulate", [&] {
      run = cli::RunSimulationFiles(
          scenario.value_or(cli::DataDir() + "/scenarios/jturn_slippery.json"), controller,
          vehicle);
      return 0;
    });
  }
  CheckPythonSignals();
  RaiseIfFailed(outcome);
  return std::move(*run);
}

// The trace as trace.csv has it: one float64 array per column, keyed by the column's name, in the
// CSV's order (a NaN where the CSV cell is empty). The columns are the rows of one (columns x rows)
// array: one allocation, filled in one pass over the trace.
py::dict TraceColumns(const SimulationResult& result) {
  std::vector<const char*> names;
  TraceRow{}.VisitColumns([&](const char* name, double) { names.push_back(name); });
  const py::ssize_t rows = static_cast<py::ssize_t>(result.trace.size());
  py::array_t<double> matrix({static_cast<py::ssize_t>(names.size()), rows});
  double* const data = matrix.mutable_data();
  for (py::ssize_t i = 0; i < rows; ++i) {
    double* cell = data + i;
    result.trace[i].VisitColumns([&](const char*, double value) {
      *cell = value;
      cell += rows;
    });
  }
  py::dict trace;
  size_t c = 0;
  for (const py::handle column : matrix) trace[names[c++]] = column;
  return trace;
}

// (trace columns, metrics.json's text, status name).
std::tuple<py::dict, std::string, std::string> Simulate(const std::optional<std::string>& scenario,
                                                        const std::string& controller,
                                                        const std::optional<std::string>& vehicle) {
  const cli::SimulationRun run = RunSimulation(scenario, controller, vehicle);
  return {TraceColumns(run.result), MetricsJson(run.result, run.scenario).dump(),
          RunStatusName(run.result.status)};
}

// The verbs run one at a time: std::cout is redirected while one runs, and the interrupt flag is
// shared.
std::mutex g_verb_mutex;

// std::cout into a string while it lives.
class CaptureStdout {
 public:
  CaptureStdout() : previous_(std::cout.rdbuf(text_.rdbuf())) {}
  ~CaptureStdout() { std::cout.rdbuf(previous_); }
  CaptureStdout(const CaptureStdout&) = delete;
  CaptureStdout& operator=(const CaptureStdout&) = delete;
  std::string text() const { return text_.str(); }

 private:
  std::ostringstream text_;
  std::streambuf* previous_;
};

// `yawlab VERB ARGV...` in-process: (exit code 0 or 1, what it printed on stdout). Its stderr
// (progress, warnings) goes where the process's goes. Exit code 2 raises (RaiseIfFailed); a Ctrl-C
// raises KeyboardInterrupt once the verb has returned (tune and fit stop at their next step and
// write the best so far, as on the command line; the others run to their end).
std::pair<int, std::string> RunVerb(const std::string& verb, const std::vector<std::string>& argv) {
  cli::VerbOutcome outcome;
  std::string output;
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(g_verb_mutex);
    cli::InterruptScope::Clear();
    {
      // Over the whole verb, not only the search: SIGINT never kills the interpreter. On leaving,
      // the interpreter's own handler is back.
      const cli::InterruptScope interrupt;
      const CaptureStdout capture;
      outcome = cli::RunVerb(verb, argv);
      output = capture.text();
    }
    interrupted = cli::InterruptScope::requested();
  }
  CheckPythonSignals();
  if (interrupted) {
    PyErr_SetString(PyExc_KeyboardInterrupt, ("yawlab " + verb + " interrupted").c_str());
    throw py::error_already_set();
  }
  RaiseIfFailed(outcome);
  return {outcome.exit_code, output};
}

const cli::VerbSpec& SpecOf(const std::string& verb) {
  const cli::VerbSpec* spec = nullptr;
  if (!cli::FindVerb(verb, nullptr, &spec)) throw InputError("yawlab: unknown verb '" + verb + "'");
  return *spec;
}

// What `yawlab VERB --help` prints.
std::string VerbHelp(const std::string& verb) {
  SpecOf(verb);
  const std::lock_guard<std::mutex> lock(g_verb_mutex);
  const CaptureStdout capture;
  RaiseIfFailed(cli::RunVerb(verb, {"--help"}));
  return capture.text();
}

// glibc gives the top of its heap back to the system once more than twice its mmap threshold is
// free there; the threshold starts at 128 KiB and only grows when a block above it is freed. Each
// simulate frees about 0.9 MB (the C++ trace, then the numpy columns when the result goes), so
// with the start values every call returned those pages and faulted them in again: 2 ms of a 9 ms
// run, where the C++ benchmark, allocating the same trace, pays nothing. Freeing one 4 MiB block
// raises the thresholds to what any process that once freed such a buffer has (4 and 8 MiB); no
// parameter is set, so glibc keeps adapting them (and a process where they are higher keeps its).
void RaiseMallocThresholds() {
  void* volatile block = std::malloc(std::size_t{4} << 20);
  std::free(block);
}

}  // namespace
}  // namespace yawlab::python

PYBIND11_MODULE(_core, m) {
  using namespace yawlab::python;
  m.doc() = "The C++ half of the yawlab module: use the functions of `yawlab`, not these.";
  m.attr("__version__") = YAWLAB_VERSION;
  RaiseMallocThresholds();
  py::register_exception<yawlab::InputError>(m, "InputError", PyExc_ValueError);

  m.def("data_dir", &yawlab::cli::DataDir,
        "The data folder the commands' defaults come from (YAWLAB_DATA_DIR when set).");
  m.def("simulate", &Simulate, py::arg("scenario"), py::arg("controller"), py::arg("vehicle"));
  m.def(
      "run_simulation_only",
      [](const std::optional<std::string>& scenario, const std::string& controller,
         const std::optional<std::string>& vehicle) {
        const yawlab::cli::SimulationRun run = RunSimulation(scenario, controller, vehicle);
        return run.result.trace.size();
      },
      py::arg("scenario"), py::arg("controller"), py::arg("vehicle"),
      "simulate's C++ part alone (the files read and the run, no conversion to Python): for "
      "bench/python_simulate_bench.py. Returns the number of trace rows.");
  m.def("run_verb", &RunVerb, py::arg("verb"), py::arg("argv"));
  m.def(
      "verb_options",
      [](const std::string& verb) {
        const yawlab::cli::VerbSpec& spec = SpecOf(verb);
        return std::make_pair(spec.Valued(), spec.Flags());
      },
      py::arg("verb"), "(options that take a value, flags) of a verb, without the '--'.");
  m.def("verb_help", &VerbHelp, py::arg("verb"));
}
