// Progress: phases map the fractions operations report, and both ways of cancelling stop them.
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>
#include <vector>

#include "tessa/errors.h"
#include "tessa/parallel.h"
#include "tessa/progress.h"
#include "tessa/quality.h"
#include "test_support.h"

namespace tessa {
namespace {

// A parallel loop over ten million elements visits each once and reports between its runs: its
// last elements see the progress it reported before them, its first see none.
TEST(Progress, ParallelLoopReportsBetweenRuns) {
  const int n = 10'000'000;
  Progress progress;
  std::vector<uint8_t> visits(n, 0);
  std::vector<float> seen(n);
  parallel_for_reporting(n, progress, 0.2, 0.6, [&](int i) {
    ++visits[i];
    seen[i] = float(progress.fraction());
  });
  EXPECT_EQ(std::count(visits.begin(), visits.end(), 1), n);
  EXPECT_EQ(seen.front(), 0.0f);
  EXPECT_GT(seen.back(), 0.2f);
  EXPECT_LT(seen.back(), 0.6f);
  EXPECT_DOUBLE_EQ(progress.fraction(), 0.6);
}

TEST(Progress, PhasesMapFractions) {
  Progress progress;
  progress.report(0.1);
  EXPECT_DOUBLE_EQ(progress.fraction(), 0.1);
  {
    auto outer = progress.phase(0.2, 0.6);
    progress.report(0.5);
    EXPECT_DOUBLE_EQ(progress.fraction(), 0.4);
    {
      auto inner = progress.phase(0.5, 1.0);  // [0.4, 0.6] overall
      progress.report(0.0);
      EXPECT_DOUBLE_EQ(progress.fraction(), 0.4);
      progress.report(0.5);
      EXPECT_DOUBLE_EQ(progress.fraction(), 0.5);
      progress.report(7.0);  // clamped to the phase's end
      EXPECT_DOUBLE_EQ(progress.fraction(), 0.6);
    }
    progress.report(1.0);  // the outer phase again
    EXPECT_DOUBLE_EQ(progress.fraction(), 0.6);
  }
  progress.report(0.75);
  EXPECT_DOUBLE_EQ(progress.fraction(), 0.75);
  progress.report(-1.0);
  EXPECT_DOUBLE_EQ(progress.fraction(), 0.0);
}

TEST(Progress, CallbackSeesTheOverallFraction) {
  std::vector<double> seen;
  Progress progress([&](double fraction) {
    seen.push_back(fraction);
    return true;
  });
  {
    auto phase = progress.phase(0.5, 1.0);
    progress.report(0.0);
    progress.report(0.5);
    progress.report(1.0);
  }
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_DOUBLE_EQ(seen[0], 0.5);
  EXPECT_DOUBLE_EQ(seen[1], 0.75);
  EXPECT_DOUBLE_EQ(seen[2], 1.0);
}

TEST(Progress, CallbackReturningFalseCancels) {
  Progress progress([](double fraction) { return fraction < 0.5; });
  EXPECT_NO_THROW(progress.report(0.2));
  EXPECT_FALSE(progress.cancelled());
  EXPECT_THROW(progress.report(0.6), Cancelled);
  EXPECT_TRUE(progress.cancelled());
  EXPECT_THROW(progress.check(), Cancelled);
}

TEST(Progress, CancelMakesCheckThrow) {
  Progress progress;
  EXPECT_NO_THROW(progress.check());
  std::thread([&] { progress.cancel(); }).join();
  EXPECT_TRUE(progress.cancelled());
  EXPECT_THROW(progress.check(), Cancelled);
  EXPECT_THROW(progress.report(0.5), Cancelled);
}

TEST(Progress, QualityReportReportsUpToOne) {
  std::vector<double> seen;
  Progress progress([&](double fraction) {
    seen.push_back(fraction);
    return true;
  });
  const Mesh sphere = test::icosphere(3);
  const Mesh torus = test::torus(40, 20);
  quality_report(sphere, &torus, {}, progress);  // a report after every 1024 faces
  ASSERT_GE(seen.size(), 3u);
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_LE(seen[i - 1], seen[i]) << "at report " << i;
  EXPECT_GE(seen.front(), 0.0);
  EXPECT_EQ(seen.back(), 1.0);
}

TEST(Progress, QualityReportStopsWhenCancelled) {
  const Mesh sphere = test::icosphere(3);
  const Mesh torus = test::torus(40, 20);
  double last = 0;
  Progress stop_halfway([&](double fraction) {
    last = fraction;
    return fraction < 0.5;
  });
  EXPECT_THROW(quality_report(sphere, &torus, {}, stop_halfway), Cancelled);
  EXPECT_LT(last, 1.0);

  Progress cancelled_before;
  cancelled_before.cancel();
  EXPECT_THROW(quality_report(sphere, nullptr, {}, cancelled_before), Cancelled);
}

}  // namespace
}  // namespace tessa
