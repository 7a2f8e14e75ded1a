#include "tuning/parallel_map.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <thread>

#include "model/io/errors.h"
#include "tuning/mpi_launcher.h"

#ifdef YAWLAB_HAVE_MPI
// The C API only: the deprecated C++ bindings would come along otherwise.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <fmt/format.h>
#include <mpi.h>
#endif

namespace yawlab {
namespace {

int g_rank = 0;
int g_size = 1;

// What a run left in its slot of the gathered bytes: its result, or why it has none.
enum Outcome : std::uint8_t { kResult = 0, kInputError = 1, kOtherError = 2 };

#ifdef YAWLAB_HAVE_MPI
bool g_initialized = false;

void Check(int code, const char* call) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw RankFailure(std::string("MPI: ") + call + " failed on rank " + std::to_string(g_rank) +
                    ": " + std::string(text, static_cast<size_t>(length)) +
                    " (a rank has died or the MPI runtime lost it); no output written");
}

// Waits for `request`, sleeping 0.2 ms between tests: a rank that is done with its share of a
// batch gives its core to the ranks (and other programs) still running instead of spinning.
void Wait(MPI_Request* request, const char* call) {
  for (;;) {
    int done = 0;
    Check(MPI_Test(request, &done, MPI_STATUS_IGNORE), call);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

// Every rank's `mine`, concatenated in rank order.
std::string AllGatherBytes(const std::string& mine, std::vector<long long>* sizes) {
  long long my_size = static_cast<long long>(mine.size());
  sizes->assign(static_cast<size_t>(g_size), 0);
  MPI_Request request;
  Check(MPI_Iallgather(&my_size, 1, MPI_LONG_LONG, sizes->data(), 1, MPI_LONG_LONG, MPI_COMM_WORLD,
                       &request),
        "MPI_Iallgather");
  Wait(&request, "MPI_Iallgather");
  std::vector<int> counts(static_cast<size_t>(g_size)), offsets(static_cast<size_t>(g_size));
  long long total = 0;
  for (int r = 0; r < g_size; ++r) {
    offsets[static_cast<size_t>(r)] = static_cast<int>(total);
    counts[static_cast<size_t>(r)] = static_cast<int>((*sizes)[static_cast<size_t>(r)]);
    total += (*sizes)[static_cast<size_t>(r)];
    if (total > INT_MAX) throw RankFailure("MPI: the results of one batch exceed 2 GB");
  }
  std::string all(static_cast<size_t>(total), '\0');
  Check(MPI_Allgatherv(mine.data(), static_cast<int>(mine.size()), MPI_CHAR, all.data(),
                       counts.data(), offsets.data(), MPI_CHAR, MPI_COMM_WORLD),
        "MPI_Allgatherv");  // the sizes are in: nobody waits long here
  return all;
}

// Each rank's share of the next batch (SharesFromThroughput); the same on every rank.
std::vector<long long> g_share;
#endif

}  // namespace

std::vector<long long> SharesFromThroughput(const std::vector<size_t>& items,
                                            const std::vector<double>& seconds,
                                            std::vector<long long> previous) {
  std::vector<double> rate(items.size(), 0.0);
  double fastest = 0.0;
  for (size_t r = 0; r < items.size(); ++r) {
    // A batch too short to time (or a rank with no item) says nothing: keep the shares.
    if (items[r] == 0 || !(seconds[r] >= 1e-3)) return previous;
    rate[r] = static_cast<double>(items[r]) / seconds[r];
    fastest = std::max(fastest, rate[r]);
  }
  for (size_t r = 0; r < items.size(); ++r) {
    // No rank below a quarter of the fastest: one slow batch must not starve a rank for good.
    previous[r] = std::max<long long>(kFullShare / 4, std::llround(kFullShare * rate[r] / fastest));
  }
  return previous;
}

std::vector<int> SplitByShares(size_t n, const std::vector<long long>& shares) {
  long long total = 0;
  for (long long s : shares) total += s;
  std::vector<long long> credit(shares.size(), 0);
  std::vector<int> owner(n, 0);
  for (size_t i = 0; i < n; ++i) {
    size_t best = 0;
    for (size_t r = 0; r < shares.size(); ++r) {
      credit[r] += shares[r];
      if (credit[r] > credit[best]) best = r;
    }
    credit[best] -= total;
    owner[i] = static_cast<int>(best);
  }
  return owner;
}

int Ranks::rank() { return g_rank; }
int Ranks::size() { return g_size; }
bool Ranks::built_with_mpi() {
#ifdef YAWLAB_HAVE_MPI
  return true;
#else
  return false;
#endif
}

MpiSession::MpiSession(int* argc, char*** argv) {
#ifdef YAWLAB_HAVE_MPI
  if (!LaunchedByMpi()) return;
  // Open MPI spins while it waits (unless oversubscribed); let it yield the core instead (the
  // user's setting wins). The long waits, at the end of each batch, sleep: Wait above.
  setenv("OMPI_MCA_mpi_yield_when_idle", "1", 0);
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    fmt::print(stderr, "yawlab: MPI_Init_thread failed\n");
    std::exit(2);
  }
  g_initialized = true;
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
#endif
}

MpiSession::~MpiSession() {
#ifdef YAWLAB_HAVE_MPI
  if (g_initialized) MPI_Finalize();
#endif
}

void AbortOtherRanks(int code) {
#ifdef YAWLAB_HAVE_MPI
  if (g_initialized && g_size > 1) {
    std::fflush(stdout);
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, code);
  }
#endif
}

void ParallelFor(int jobs, size_t n, const std::function<void(size_t)>& fn) {
  std::vector<std::exception_ptr> errors(n);
  if (jobs <= 1 || n <= 1) {
    for (size_t i = 0; i < n; ++i) {
      try {
        fn(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  } else {
    std::atomic<size_t> next{0};
    std::vector<std::thread> pool;
    const size_t threads = std::min<size_t>(static_cast<size_t>(jobs), n);
    for (size_t k = 0; k < threads; ++k) {
      pool.emplace_back([&]() {
        for (;;) {
          const size_t i = next.fetch_add(1);
          if (i >= n) return;
          try {
            fn(i);
          } catch (...) {
            errors[i] = std::current_exception();
          }
        }
      });
    }
    for (std::thread& t : pool) t.join();
  }
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

void ParallelRun(int jobs, size_t n, const std::function<void(size_t)>& run,
                 const std::function<void(size_t, ByteWriter&)>& save,
                 const std::function<void(size_t, ByteReader&)>& load) {
  if (g_size <= 1) {
    ParallelFor(jobs, n, run);
    return;
  }
#ifdef YAWLAB_HAVE_MPI
  const size_t ranks = static_cast<size_t>(g_size), me = static_cast<size_t>(g_rank);
  if (g_share.size() != ranks) g_share.assign(ranks, kFullShare);
  const std::vector<int> owner = SplitByShares(n, g_share);
  std::vector<size_t> my_items;
  for (size_t i = 0; i < n; ++i) {
    if (owner[i] == g_rank) my_items.push_back(i);
  }
  std::vector<std::string> slots(my_items.size());
  const auto start = std::chrono::steady_clock::now();
  ParallelFor(jobs, my_items.size(), [&](size_t k) {
    const size_t i = my_items[k];
    ByteWriter w;
    try {
      run(i);
      w(static_cast<std::uint8_t>(kResult));
      save(i, w);
    } catch (const InputError& e) {
      w = ByteWriter();
      w(static_cast<std::uint8_t>(kInputError));
      w(std::string(e.what()));
    } catch (const std::exception& e) {
      w = ByteWriter();
      w(static_cast<std::uint8_t>(kOtherError));
      w(std::string(e.what()));
    }
    slots[k] = w.Take();
  });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ByteWriter packed;
  packed(seconds);
  for (const std::string& s : slots) packed(s);
  std::vector<long long> sizes;
  const std::string all = AllGatherBytes(packed.bytes(), &sizes);

  // Unpack rank by rank, each rank's slots in index order (every rank has the same `owner`); then
  // learn each rank's throughput for the next split.
  size_t first_error = n;
  std::uint8_t error_kind = kResult;
  std::string error_text;
  size_t offset = 0;
  std::vector<double> rank_seconds(ranks, 0.0);
  std::vector<size_t> rank_items(ranks, 0);
  for (size_t r = 0; r < ranks; ++r) {
    const std::string block = all.substr(offset, static_cast<size_t>(sizes[r]));
    offset += static_cast<size_t>(sizes[r]);
    ByteReader blocks(block);
    blocks(rank_seconds[r]);
    for (size_t i = 0; i < n; ++i) {
      if (owner[i] != static_cast<int>(r)) continue;
      ++rank_items[r];
      std::string slot;
      blocks(slot);
      ByteReader reader(slot);
      std::uint8_t outcome = kResult;
      reader(outcome);
      if (outcome != kResult) {
        if (i < first_error) {
          first_error = i;
          error_kind = outcome;
          reader(error_text);
        }
      } else if (r != me) {
        load(i, reader);
      }
    }
  }
  g_share = SharesFromThroughput(rank_items, rank_seconds, g_share);
  if (first_error < n) {
    if (error_kind == kInputError) throw InputError(error_text);
    throw std::runtime_error(error_text);
  }
#else
  (void)save;
  (void)load;
#endif
}

void RunJobs(int jobs, const std::vector<ParallelJob>& list) {
  ParallelRun(
      jobs, list.size(), [&](size_t i) { list[i].run(); },
      [&](size_t i, ByteWriter& w) { list[i].save(w); },
      [&](size_t i, ByteReader& r) { list[i].load(r); });
}

bool AnyRank(bool flag) {
#ifdef YAWLAB_HAVE_MPI
  if (g_size > 1) {
    int mine = flag ? 1 : 0, any = 0;
    Check(MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
    return any != 0;
  }
#endif
  return flag;
}

}  // namespace yawlab
