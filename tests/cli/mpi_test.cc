// Under `mpirun -np 2` (tuning/parallel_map.h): montecarlo, tune and suite write the bytes one
// process writes, and a rank that dies fails the run without a montecarlo.json. Skipped in a build
// without MPI.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/run_yawlab.h"

namespace yawlab {
namespace {

using test::ExpectSameBytes;
using test::Files;
using test::RunAndCollect;

// Idle ranks yield the core (the machine is shared), as root (CI's user), on any core count.
std::string Mpirun(int ranks) {
  return std::string(YAWLAB_MPIEXEC) +
         " --allow-run-as-root --oversubscribe --mca mpi_yield_when_idle 1 -np " +
         std::to_string(ranks);
}

#define SKIP_WITHOUT_MPI() \
  if (std::string(YAWLAB_MPIEXEC).empty()) GTEST_SKIP() << "built without MPI"

TEST(Mpi, MontecarloWritesTheBytesOfOneProcess) {
  SKIP_WITHOUT_MPI();
  const std::string dir = test::ScratchWithData("mpi_mc");
  const std::string args =
      "montecarlo --scenarios data/scenarios/jturn_slippery.json,data/scenarios/dlc_gravel.json "
      "--samples 24 --seed 3 --quiet --jobs 1 --no-plots --out mc";
  const Files one = RunAndCollect(dir, args, "mc");
  const Files ranks = RunAndCollect(dir, args, "mc", nullptr, Mpirun(2));
  ExpectSameBytes(one, ranks);
  EXPECT_EQ(one.count("montecarlo.json"), 1u);
}

TEST(Mpi, TuneWritesTheBytesOfOneProcess) {
  SKIP_WITHOUT_MPI();
  const std::string dir = test::ScratchWithData("mpi_tune");
  const std::string args =
      "tune --controller data/controllers/msmc_start.json --scenarios "
      "data/scenarios/jturn_slippery.json,data/scenarios/dlc_gravel.json --uncertainty none "
      "--max-evals 12 --quiet --seed 3 --jobs 1 --out tuned.json";
  ExpectSameBytes(RunAndCollect(dir, args, "tuned.json"),
                  RunAndCollect(dir, args, "tuned.json", nullptr, Mpirun(2)));
}

TEST(Mpi, SuiteWritesTheBytesOfOneProcess) {
  SKIP_WITHOUT_MPI();
  const std::string dir = test::ScratchWithData("mpi_suite");
  // Against two threads of one process (the same bytes as one thread: determinism_test.cc).
  const std::string args =
      "suite --controller data/controllers/msmc_default.json --no-plots --out suite --jobs ";
  const Files one = RunAndCollect(dir, args + "2", "suite");
  ExpectSameBytes(one, RunAndCollect(dir, args + "1", "suite", nullptr, Mpirun(2)));
  EXPECT_EQ(one.count("suite_summary.json"), 1u);
}

// Rank 1 is killed one second into a long run: the run fails, and no montecarlo.json appears.
TEST(Mpi, ARankThatDiesFailsTheRunAndWritesNothing) {
  SKIP_WITHOUT_MPI();
  const std::string dir = test::ScratchWithData("mpi_dead");
  std::ofstream(dir + "/rank.sh")
      << "if [ \"$OMPI_COMM_WORLD_RANK\" = 1 ]; then (sleep 1; kill -9 $$) & fi\n"
      << "exec '" << YAWLAB_BINARY
      << "' montecarlo --samples 1000000 --jobs 1 --no-plots --quiet --out mc\n";
  const std::string command = "cd '" + dir + "' && " + Mpirun(2) + " sh rank.sh >out.txt 2>err.txt";
  const int status = std::system(command.c_str());
  EXPECT_NE(status, 0);
  EXPECT_FALSE(std::filesystem::exists(dir + "/mc/montecarlo.json"));
}

}  // namespace
}  // namespace yawlab
