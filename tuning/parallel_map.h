// Spreading independent runs over threads and, in a build with MPI (CMake YAWLAB_MPI, found
// MPI), over the ranks of `mpirun -np R` (docs/montecarlo.md "MPI").
//
// The model is SPMD: every rank runs the whole command (reads the same inputs, makes the same
// decisions); only where a command has a batch of independent runs does ParallelRun split them.
// The items are interleaved over the ranks in proportion to each rank's throughput in the
// previous batch (equal shares at first), and run there on up to `jobs` threads (dynamic order
// within the rank); then every rank receives every result, so all ranks continue
// with identical data and the output cannot depend on R or on `jobs`. Only the root rank (0)
// prints and writes files (Ranks::root()).
//
// Faults: MPI errors return (MPI_ERRORS_RETURN) instead of aborting; every call's code is checked
// and a failure throws RankFailure naming the call, so a command stops with a clear message and
// writes nothing. A rank that is killed is normally reported by mpirun itself, which then ends
// every rank (Open MPI does); either way no output file is written half (atomic writes, and the
// root writes only after the last gather). What is not detectable: a rank that hangs without
// dying (the others wait in the next collective until mpirun or the batch system's time limit
// ends the job).
//
// Without MPI (or with one rank) ParallelRun is ParallelFor: no bytes are made or copied.
#pragma once

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tuning/byte_codec.h"

namespace yawlab {

// An MPI call failed (a rank died, the network went away): the run cannot complete.
class RankFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Ranks {
 public:
  // This process's rank and the number of ranks (0 and 1 without MPI or before Init).
  static int rank();
  static int size();
  static bool root() { return rank() == 0; }
  // Whether this build has MPI.
  static bool built_with_mpi();
};

// MPI_Init_thread (funneled: only the main thread calls MPI) for the lifetime of the object, with
// MPI_ERRORS_RETURN on the world communicator; MPI_Finalize at its end. A no-op without MPI or
// when the process was not started by an MPI launcher and MPI is not needed (one rank).
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

// Ends every rank with `code` (MPI_Abort) when there is more than one; else returns (the caller
// then returns `code` from main).
void AbortOtherRanks(int code);

// Calls fn(0) ... fn(n - 1) on up to `jobs` threads of this process (inline when jobs <= 1). If
// calls throw, the exception of the lowest index is rethrown after all have finished.
void ParallelFor(int jobs, size_t n, const std::function<void(size_t)>& fn);

// Runs run(i) for every i in [0, n) over the ranks and threads (see the top); run(i) stores its
// result in the caller's slot i. With more than one rank, save(i, w) then encodes slot i on the
// rank that ran it and load(i, r) decodes it into slot i on every other rank. If runs throw, the
// exception of the lowest index is rethrown on every rank (as InputError if it was one, else as
// std::runtime_error with its message) once every result is in.
void ParallelRun(int jobs, size_t n, const std::function<void(size_t)>& run,
                 const std::function<void(size_t, ByteWriter&)>& save,
                 const std::function<void(size_t, ByteReader&)>& load);

// ParallelRun for a vector of results: out[i] = fn(i); T is encoded with ByteWriter (trivially
// copyable, or with a Fields overload).
template <class T, class Fn>
void ParallelMap(int jobs, std::vector<T>* out, Fn fn) {
  ParallelRun(
      jobs, out->size(), [&](size_t i) { (*out)[i] = fn(i); },
      [&](size_t i, ByteWriter& w) { w(static_cast<const T&>((*out)[i])); },
      [&](size_t i, ByteReader& r) { r((*out)[i]); });
}

// One run of a heterogeneous batch: what it computes into the caller's variables, and how those
// variables travel to the other ranks (MakeJob: one field list for both directions).
struct ParallelJob {
  std::function<void()> run;
  std::function<void(ByteWriter&)> save;
  std::function<void(ByteReader&)> load;
};
// `fields` is a generic callable fields(io) calling io(x) on every variable `run` sets.
template <class FieldList>
ParallelJob MakeJob(std::function<void()> run, FieldList fields) {
  return {std::move(run), [fields](ByteWriter& w) { fields(w); },
          [fields](ByteReader& r) { fields(r); }};
}
// ParallelRun over the jobs.
void RunJobs(int jobs, const std::vector<ParallelJob>& list);

// How ParallelRun splits a batch over R ranks; pure functions, the same on every rank.
// A rank's share is in parts of kFullShare; the fastest rank has the full share.
constexpr long long kFullShare = 1024;
// The rank of each of n items: interleaved (neighbouring items go to different ranks, so a list
// ordered by cost is spread evenly), each rank taking items in proportion to its share (smooth
// weighted round robin, in integers). Equal shares give i % R.
std::vector<int> SplitByShares(size_t n, const std::vector<long long>& shares);
// The shares for the next batch: each rank's items per second in the last one (`items` run in
// `seconds` of wall time), relative to the fastest, never below a quarter. `previous` is returned
// unchanged when a rank had no item or a time under 1 ms. Ranks are rarely equally fast (a core
// the machine also gives to other work, a slower node), and a static split would wait for the
// slowest rank at every gather. The results never depend on the split.
std::vector<long long> SharesFromThroughput(const std::vector<size_t>& items,
                                            const std::vector<double>& seconds,
                                            std::vector<long long> previous);

// True on every rank when `flag` is true on any (an MPI_LOR reduction; `flag` itself without MPI).
bool AnyRank(bool flag);

}  // namespace yawlab
