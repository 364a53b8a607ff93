// Batch against the paper's method and the Cramer-Rao bound on the same simulated runs.
#include <gtest/gtest.h>

#include "fmcwnet/calibration/faults_montecarlo.hpp"

namespace fc = fmcwnet::calibration;
using fmcwnet::deg_to_rad;

namespace {

fc::FaultMonteCarloOptions study(int runs, const std::string& faults, int threads) {
  fc::FaultMonteCarloOptions o;
  o.paper.runs = runs;
  o.paper.seed = 2024;
  o.paper.threads = threads;
  o.faults = fc::parse_faults(faults);
  return o;
}

}  // namespace

// Section 3 of the paper: the batch solve is efficient (RMSE within 1.2x the bound; with 60 runs
// the RMSE estimate itself scatters by about 1/sqrt(2*60) = 9 %) and beats the paper's method.
TEST(BatchMonteCarlo, PaperErrorModelRmseWithinCrbAndBetterThanPaper) {
  for (const char* name : {"triangle", "square"}) {
    const fc::FaultMonteCarloResult r =
        fc::fault_montecarlo(fc::builtin_layout(name), study(60, "none", 2));
    double batch = 0.0, paper = 0.0;
    for (const fc::FaultRadarSummary& s : fc::summarize(r)) {
      EXPECT_EQ(s.batch.failed_runs, 0);
      EXPECT_LE(s.rmse_over_crb, 1.2) << name;
      EXPECT_GT(s.rmse_over_crb, 0.75) << name;
      batch += s.batch.rmse_rad * s.batch.rmse_rad;
      paper += s.paper.rmse_rad * s.paper.rmse_rad;
    }
    EXPECT_LT(batch, paper) << name;
  }
}

TEST(BatchMonteCarlo, RealisticFaultsStayWithinTheTargets) {
  for (const char* name : {"triangle", "square"}) {
    const fc::FaultMonteCarloResult r =
        fc::fault_montecarlo(fc::builtin_layout(name), study(40, "realistic", 2));
    // False plots are uniform over the coverage: a rare one lands on the track and fits.
    EXPECT_GE(r.false_plots_rejected.sum(), 0.99 * r.false_plots.sum()) << name;
    for (const fc::FaultRadarSummary& s : fc::summarize(r)) {
      EXPECT_EQ(s.batch.failed_runs, 0);
      EXPECT_LE(s.batch.worst_rad, deg_to_rad(0.3)) << name;
      EXPECT_LE(s.batch.max_worsening_rad, deg_to_rad(0.2)) << name;
      EXPECT_LT(s.batch.rmse_rad, s.paper.rmse_rad) << name;
    }
  }
}

TEST(BatchMonteCarlo, SameNumbersOnOneAndTwoThreads) {
  const fc::Layout layout = fc::builtin_layout("square");
  const fc::FaultMonteCarloResult a = fc::fault_montecarlo(layout, study(6, "realistic", 1));
  const fc::FaultMonteCarloResult b = fc::fault_montecarlo(layout, study(6, "realistic", 2));
  EXPECT_EQ(a.batch_rad, b.batch_rad);
  EXPECT_EQ(a.paper_rad, b.paper_rad);
  EXPECT_EQ(a.crb_rad, b.crb_rad);
  EXPECT_EQ(a.batch_std_rad, b.batch_std_rad);
  EXPECT_EQ(a.batch_rejected, b.batch_rejected);
  // A chunk of the study (runs 4 and 5) gives the same rows.
  fc::FaultMonteCarloOptions chunk = study(2, "realistic", 2);
  chunk.paper.first_run = 4;
  const fc::FaultMonteCarloResult c = fc::fault_montecarlo(layout, chunk);
  EXPECT_EQ(c.batch_rad, a.batch_rad.bottomRows(2));
  EXPECT_EQ(c.paper_rad, a.paper_rad.bottomRows(2));
}
