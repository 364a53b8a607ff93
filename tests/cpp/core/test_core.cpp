#include <fmcwnet/core.hpp>

#include <gtest/gtest.h>

#include <numeric>
#include <thread>
#include <vector>

#include "core/parallel.hpp"

namespace fmcwnet {
namespace {

TEST(Angles, WrapIsHalfOpenAtMinusPi) {
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(deg_to_rad(190.0)), deg_to_rad(-170.0), 1e-12);
  EXPECT_NEAR(wrap_angle(deg_to_rad(-190.0)), deg_to_rad(170.0), 1e-12);
}

TEST(Angles, CircularMeanAcrossPlusMinus180) {
  const std::vector<double> a{deg_to_rad(179.0), deg_to_rad(-179.0), deg_to_rad(178.0),
                              deg_to_rad(-178.0)};
  EXPECT_NEAR(std::abs(wrap_angle(circular_mean(a.begin(), a.end()) - kPi)), 0.0, 1e-12);
}

TEST(Angles, AzimuthIsClockwiseFromNorth) {
  EXPECT_NEAR(azimuth_of(0.0, 1.0), 0.0, 1e-15);
  EXPECT_NEAR(azimuth_of(1.0, 0.0), kPi / 2, 1e-15);
  EXPECT_NEAR(azimuth_of(-1.0, 0.0), -kPi / 2, 1e-15);
}

TEST(Random, SameSeedSameStreamSameNumbers) {
  Rng a(42, 7), b(42, 7), c(42, 8);
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    (void)c;
  }
  Rng d(42, 7), e(42, 8);
  EXPECT_NE(d.next_u64(), e.next_u64());
}

TEST(Random, NormalMomentsMatch) {
  Rng r(1);
  const int n = 200000;
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    s += x;
    s2 += x * x;
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));       // 5 sigma of the sample mean
  EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / n));  // 5 sigma of the sample variance
}

TEST(Parallel, ResultIndependentOfThreadCount) {
  auto run = [](int threads) {
    std::vector<double> out(1000);
    parallel_for(out.size(), threads, [&](std::size_t i) {
      Rng r(9, i);
      out[i] = r.normal();
    });
    return out;
  };
  EXPECT_EQ(run(1), run(2));
  EXPECT_EQ(run(1), run(5));
}

TEST(Parallel, RethrowsWorkerError) {
  EXPECT_THROW(
      parallel_for(100, 2, [](std::size_t i) { FMCWNET_REQUIRE(i != 57, "row " << i << ": bad"); }),
      InvalidInput);
}

// parallel_for_static: every index once, index i on thread i mod T, the same threads call after
// call (the caller takes t = 0), errors rethrown on the caller.
TEST(Parallel, StaticScheduleRunsEachIndexOnItsThread) {
  WorkerPool pool(2);
  PoolScope scope(pool);
  std::vector<std::thread::id> first(9), second(9);
  std::vector<int> count(9, 0);
  parallel_for_static(first.size(), 2, [&](std::size_t i) {
    first[i] = std::this_thread::get_id();
    ++count[i];
  });
  parallel_for_static(second.size(), 2,
                      [&](std::size_t i) { second[i] = std::this_thread::get_id(); });
  EXPECT_EQ(count, std::vector<int>(9, 1));
  EXPECT_EQ(first, second);
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i], first[i % 2]);
    EXPECT_EQ(first[i] == std::this_thread::get_id(), i % 2 == 0) << i;
  }
  EXPECT_THROW(parallel_for_static(
                   9, 2, [](std::size_t i) { FMCWNET_REQUIRE(i != 5, "row " << i << ": bad"); }),
               InvalidInput);
}

TEST(Error, StructuredFieldsAndOneLine) {
  try {
    FMCWNET_REQUIRE_AT(false, "plots", 3, "range_m", "must be finite, got " << 1.5);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.source(), "plots");
    EXPECT_EQ(e.index(), 3);
    EXPECT_EQ(e.field(), "range_m");
    EXPECT_EQ(e.reason(), "must be finite, got 1.5");
    EXPECT_STREQ(e.what(), "plots: index 3, field 'range_m': must be finite, got 1.5");
  }
  try {
    FMCWNET_REQUIRE_AT(false, "options", InvalidInput::kNoIndex, "", "bad");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.index(), InvalidInput::kNoIndex);
    EXPECT_STREQ(e.what(), "options: bad");
  }
}

TEST(Error, MessageNamesFieldAndRow) {
  try {
    FMCWNET_REQUIRE(false, "row " << 3 << ", field range_m: must be finite");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "row 3, field range_m: must be finite");
  }
}

}  // namespace
}  // namespace fmcwnet
