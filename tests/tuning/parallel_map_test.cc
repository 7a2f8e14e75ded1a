// How a batch is split over MPI ranks: SplitByShares and SharesFromThroughput are pure, so the
// split is tested here without MPI (tests/cli/mpi_test.cc runs the real thing under mpirun).
#include "tuning/parallel_map.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

namespace yawlab {
namespace {

std::vector<size_t> Counts(const std::vector<int>& owner, size_t ranks) {
  std::vector<size_t> counts(ranks, 0);
  for (int r : owner) ++counts[static_cast<size_t>(r)];
  return counts;
}

TEST(SplitByShares, EqualSharesAreTheRoundRobinOfIModuloR) {
  const std::vector<int> owner = SplitByShares(10, {kFullShare, kFullShare, kFullShare});
  for (size_t i = 0; i < owner.size(); ++i) EXPECT_EQ(owner[i], static_cast<int>(i % 3)) << i;
}

TEST(SplitByShares, ItemsFollowTheSharesAndStayInterleaved) {
  // Rank 1 did half the items per second of rank 0: it gets a third of the batch, never two
  // neighbouring items, and each prefix of the list is split in the same proportion (a list
  // ordered by cost loads both ranks alike).
  const std::vector<int> owner = SplitByShares(300, {kFullShare, kFullShare / 2});
  EXPECT_EQ(Counts(owner, 2), (std::vector<size_t>{200, 100}));
  for (size_t i = 1; i < owner.size(); ++i) {
    EXPECT_FALSE(owner[i] == 1 && owner[i - 1] == 1) << "items " << i - 1 << " and " << i;
  }
  for (size_t n = 3; n <= owner.size(); n += 3) {
    const std::vector<int> prefix(owner.begin(), owner.begin() + static_cast<long>(n));
    EXPECT_EQ(Counts(prefix, 2)[1], n / 3) << "first " << n;
  }
}

TEST(SplitByShares, EveryItemHasARankForAnyShares) {
  const std::vector<int> owner = SplitByShares(1001, {700, 256, 1024, 333});
  const std::vector<size_t> counts = Counts(owner, 4);
  const double total = 700 + 256 + 1024 + 333;
  const double share[] = {700, 256, 1024, 333};
  for (size_t r = 0; r < 4; ++r) {
    // Smooth weighted round robin is within one item of the exact proportion.
    EXPECT_LE(std::abs(static_cast<double>(counts[r]) - 1001 * share[r] / total), 1.0) << r;
  }
}

TEST(SharesFromThroughput, TheFastestRankHasTheFullShare) {
  // Rank 0: 64 items in 0.5 s (128/s); rank 1: 64 in 0.65 s (98.5/s).
  const std::vector<long long> shares =
      SharesFromThroughput({64, 64}, {0.5, 0.65}, {kFullShare, kFullShare});
  EXPECT_EQ(shares[0], kFullShare);
  EXPECT_EQ(shares[1], 788);  // round(1024 * 0.5 / 0.65)
}

TEST(SharesFromThroughput, NoRankFallsBelowAQuarter) {
  const std::vector<long long> shares =
      SharesFromThroughput({64, 64}, {0.1, 10.0}, {kFullShare, kFullShare});
  EXPECT_EQ(shares[1], kFullShare / 4);
}

TEST(SharesFromThroughput, ABatchThatSaysNothingKeepsTheShares) {
  const std::vector<long long> previous = {kFullShare, 600};
  EXPECT_EQ(SharesFromThroughput({64, 0}, {0.5, 0.0}, previous), previous);   // a rank idle
  EXPECT_EQ(SharesFromThroughput({1, 1}, {1e-4, 2e-4}, previous), previous);  // too short to time
}

}  // namespace
}  // namespace yawlab
