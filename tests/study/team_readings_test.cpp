// The team's readings in the study: a study with its own weights has the paper's tables, the
// current-goal weight sweep picks a weight per team size, the straight PtP never walks back,
// and the start and goal-weight rules reach the runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/csv.h"
#include "study/comparisons.h"
#include "study/goal_weight_sweep.h"
#include "study/study_report.h"
#include "study/study_runner.h"
#include "support/file_contents.h"
#include "support/temp_dir.h"

namespace bionic::study {
namespace {

namespace fs = std::filesystem;

using testing::Slurp;

StudyConfig Small(const fs::path& out, std::vector<RunSpec> runs) {
  StudyConfig config;
  config.maps = 3;
  config.seed = 5;
  config.width = config.height = 30;
  config.simulation.total_steps = 48;
  config.runs = std::move(runs);
  config.jobs = 2;
  config.out_dir = out.string();
  return config;
}

TEST(TeamReadings, AStudyWithItsOwnWeightsHasThePapersTables) {
  const fs::path out = bionic::testing::TestTempDir("bionic_weighted_study");
  std::vector<RunSpec> runs = StudyConfig::CrossProduct({"ptp", "sbs"}, {1, 2}, {"none"});
  for (RunSpec& r : runs) r.weights = search::SbsWeights{1, 10, 0.1, 0.1, 10, 0.01};
  const StudyConfig config = Small(out, runs);
  ASSERT_TRUE(RunStudy(config, nullptr).ok());
  StatusOr<StudyResults> results = LoadResults(config);
  ASSERT_TRUE(results.ok());
  for (const ConfigResults& c : results->configs) EXPECT_FALSE(c.weight_variant) << c.spec.Key();
  EXPECT_EQ(SbsVersusPtp(*results, 0.1, 0.05).size(), 2u * 3 * kMetricCount);
  EXPECT_EQ(AgentsVersusHalf(*results, 0.05, 0.05).size(), 1u * 3 * kMetricCount);
  EXPECT_EQ(AggregateSseTest(*results, 0.1).size(), 3u);
  ASSERT_TRUE(WriteReport(*results, 0.0).ok());
  const std::string report = Slurp(out / "report.md");
  EXPECT_NE(report.find("| SBS N=2 | 100% |"), std::string::npos) << report;
  EXPECT_NE(report.find("| N=2 | T=25% |"), std::string::npos);       // Table 2
  EXPECT_NE(report.find("| N=2 vs 1 | T=25% |"), std::string::npos);  // Table 3
  // The paper's claims for this study: those without 4, 8 or 16 agents are unknown ("?").
  EXPECT_NE(report.find("## Claims of the paper's Results"), std::string::npos);
  EXPECT_NE(report.find("| C8 PtP never"), std::string::npos);
  EXPECT_NE(report.find("| C13 "), std::string::npos);
  auto table1 = ReadCsvFile((out / "table1.csv").string());
  ASSERT_TRUE(table1.ok());
  EXPECT_EQ(table1->rows.size(), 4u * 3 * kMetricCount + 4 * 5);  // means, then team events
}

TEST(TeamReadings, TheSweepRunsEveryWeightForEveryTeamSizeAndNamesTheBest) {
  const fs::path out = bionic::testing::TestTempDir("bionic_goal_weight_sweep");
  const StudyConfig config = Small(out, GoalWeightSweepRuns({0.3, 3, 100}, {1, 2}));
  ASSERT_EQ(config.runs.size(), 6u);
  ASSERT_TRUE(RunStudy(config, nullptr).ok());
  StatusOr<StudyResults> results = LoadResults(config);
  ASSERT_TRUE(results.ok());
  // Several weights of one team size are variants: ranked by the sweep, not paired in tables.
  for (const ConfigResults& c : results->configs) EXPECT_TRUE(c.weight_variant);
  StatusOr<std::vector<SweepChoice>> choices = WriteGoalWeightSweep(*results);
  ASSERT_TRUE(choices.ok()) << choices.status().ToString();
  ASSERT_EQ(choices->size(), 2u);
  // The best weight of each team size has the lowest score of the scores file, ≥ 1.
  auto scores = ReadCsvFile((out / "goal_weight_sweep_scores.csv").string());
  ASSERT_TRUE(scores.ok());
  ASSERT_EQ(scores->rows.size(), 6u);
  for (const SweepChoice& choice : *choices) {
    double lowest = 1e300, best_weight = -1;
    for (const std::vector<std::string>& row : scores->rows) {
      if (std::stoi(row[0]) != choice.agents) continue;
      const double score = std::stod(row[2]);
      EXPECT_GE(score, 1.0 - 1e-12);
      if (score < lowest) lowest = score, best_weight = std::stod(row[1]);
    }
    EXPECT_EQ(choice.best_weight, best_weight) << choice.agents;
    EXPECT_NEAR(choice.best_score, lowest, 1e-6);
  }
  // The choices as a rule the study and the planner take.
  const std::string rule = SweepRuleName({{1, 3.0, 1.0}, {4, 10.0, 1.0}});
  EXPECT_EQ(rule, "table:1=3,4=10");
  EXPECT_EQ(search::GoalWeightRule::Parse(rule)->For(2), 3.0);
  const std::string md = Slurp(out / "goal_weight_sweep.md");
  EXPECT_NE(md.find("| 2 | 100 | 3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("--goal-weight table:1="), std::string::npos);
  // One weight for both sizes: the lowest mean of the two sizes' scores.
  std::map<double, double> mean_score;
  for (const std::vector<std::string>& row : scores->rows) {
    mean_score[std::stod(row[1])] += std::stod(row[2]) / 2;
  }
  const auto pooled = std::min_element(mean_score.begin(), mean_score.end(),
                                       [](auto& a, auto& b) { return a.second < b.second; });
  std::ostringstream expected;
  expected << "sizes): `--goal-weight fixed:" << pooled->first << "`";
  EXPECT_NE(md.find(expected.str()), std::string::npos) << md;
}

// Revisits of PtP over a run: samples of a cell the same agent had measured.
int PtpRevisits(search::PtpRoute route) {
  SimulationOptions options;
  options.total_steps = 300;
  options.ptp_route = route;
  fields::FbmOptions fbm;
  fbm.width = fbm.height = 30;
  auto truth = fields::FractionalBrownianField(fbm, 11);
  EXPECT_TRUE(truth.ok());
  RunSpec ptp;
  ptp.strategy = "ptp";
  auto run = SimulateRun(ptp, *truth, fields::ObstacleMask::None(30, 30), options, 11, {});
  EXPECT_TRUE(run.ok()) << run.status().ToString();
  int revisits = 0;
  for (const StepMetrics& s : run->steps) revisits += s.events.revisits;
  return revisits;
}

TEST(TeamReadings, TheStraightPtpRouteRevisitsLessThanReplannedAStar) {
  const int astar = PtpRevisits(search::PtpRoute::kAStar);
  const int line = PtpRevisits(search::PtpRoute::kLine);
  EXPECT_LT(line, astar);
  // A line never turns back, so a revisit happens only where a new goal's line crosses an old
  // one: far fewer than one sample in ten.
  EXPECT_LT(line, 30);
}

TEST(TeamReadings, TheStartAndGoalWeightRulesReachTheRuns) {
  fields::FbmOptions fbm;
  fbm.width = fbm.height = 30;
  auto truth = fields::FractionalBrownianField(fbm, 4);
  ASSERT_TRUE(truth.ok());
  const fields::ObstacleMask open = fields::ObstacleMask::None(30, 30);
  RunSpec sbs;
  sbs.agents = 4;
  auto sse = [&](const SimulationOptions& options) {
    auto run = SimulateRun(sbs, *truth, open, options, 4, {});
    EXPECT_TRUE(run.ok()) << run.status().ToString();
    return run->steps.back().score.sse;
  };
  SimulationOptions options;
  options.total_steps = 80;
  options.goal_weight = *search::GoalWeightRule::Parse("paper");
  const double centre_paper = sse(options);
  options.start = *search::StartRule::Parse("ring:8");
  const double ring_paper = sse(options);
  options.goal_weight = *search::GoalWeightRule::Parse("fixed:30");
  const double ring_fixed = sse(options);
  EXPECT_NE(centre_paper, ring_paper);
  EXPECT_NE(ring_paper, ring_fixed);
  // A run's own weights win over the rule.
  sbs.weights = search::GoalWeightRule::Parse("paper")->Weights(4);
  EXPECT_EQ(sse(options), ring_paper);
}

}  // namespace
}  // namespace bionic::study
