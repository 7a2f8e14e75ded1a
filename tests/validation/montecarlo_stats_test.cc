// The statistics of yawlab montecarlo (validation/montecarlo_stats.h) against known values.
#include "validation/montecarlo_stats.h"

#include <gtest/gtest.h>

#include <cmath>

namespace yawlab {
namespace {

TEST(MonteCarloStats, ClopperPearsonKnownValues) {
  // Clopper and Pearson's exact interval, as tabulated (and R's binom.test).
  auto ci = ClopperPearson(0, 10);
  EXPECT_EQ(ci.first, 0.0);
  EXPECT_NEAR(ci.second, 0.3084971, 1e-7);  // 1 - 0.025^(1/10)
  ci = ClopperPearson(5, 10);
  EXPECT_NEAR(ci.first, 0.1870860, 1e-7);
  EXPECT_NEAR(ci.second, 0.8129140, 1e-7);
  ci = ClopperPearson(10, 10);
  EXPECT_NEAR(ci.first, 0.6915029, 1e-7);
  EXPECT_EQ(ci.second, 1.0);
  ci = ClopperPearson(1, 100);
  EXPECT_NEAR(ci.first, 0.000253146033, 1e-11);  // 1 - 0.975^(1/100)
  EXPECT_NEAR(ci.second, 0.0544593854, 1e-9);
  ci = ClopperPearson(0, 10000);
  EXPECT_NEAR(ci.second, 1.0 - std::pow(0.025, 1e-4), 1e-12);
  ci = ClopperPearson(0, 0);
  EXPECT_EQ(ci.first, 0.0);
  EXPECT_EQ(ci.second, 1.0);
}

TEST(MonteCarloStats, BinomialCdf) {
  EXPECT_NEAR(BinomialCdf(0, 10, 0.5), 1.0 / 1024.0, 1e-15);
  EXPECT_NEAR(BinomialCdf(5, 10, 0.5), 638.0 / 1024.0, 1e-14);
  EXPECT_EQ(BinomialCdf(10, 10, 0.3), 1.0);
}

TEST(MonteCarloStats, PercentileIsType7) {
  const std::vector<double> v = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(Percentile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Percentile(v, 0.05), 1.15);
  EXPECT_DOUBLE_EQ(Percentile(v, 0.95), 3.85);
  EXPECT_DOUBLE_EQ(Percentile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile({7.0}, 0.95), 7.0);
}

}  // namespace
}  // namespace yawlab
