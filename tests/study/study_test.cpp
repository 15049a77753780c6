// A reduced study, end to end: structure of the outputs, determinism, resuming, dumps.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/csv.h"
#include "study/study_report.h"
#include "study/study_runner.h"

namespace bionic::study {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

StudyConfig SmallStudy(const std::string& out) {
  StudyConfig config;
  config.maps = 2;
  config.seed = 3;
  config.width = 40;
  config.height = 40;
  config.simulation.total_steps = 60;
  config.runs = StudyConfig::CrossProduct({planning::Strategy::kSpiral, planning::Strategy::kPtp,
                                           planning::Strategy::kSbs, planning::Strategy::kWander},
                                          {1, 2}, {"none"});
  RunSpec obstacles;
  obstacles.agents = 2;
  obstacles.obstacles = "blocks";
  config.runs.push_back(obstacles);
  config.jobs = 2;
  config.out_dir = out;
  return config;
}

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("bionic_study_" + name);
  fs::remove_all(dir);
  return dir;
}

TEST(Simulation, MilestonesAndStartCells) {
  EXPECT_EQ(MilestoneStep(25, 800, 1), 200);
  EXPECT_EQ(MilestoneStep(25, 800, 16), 13);  // 12.5 steps: the first reaching 200
  EXPECT_EQ(MilestoneStep(100, 800, 16), 50);
  EXPECT_EQ(MilestoneStep(50, 800, 8), 50);
  const fields::ObstacleMask mask = fields::ObstacleMask::None(100, 100);
  const std::vector<planning::Cell> cells = StartCells(mask, 16);
  ASSERT_EQ(cells.size(), 16u);
  EXPECT_EQ(cells.front(), (planning::Cell{50, 50}));
  for (size_t i = 0; i < cells.size(); ++i) {
    EXPECT_LE(planning::ChebyshevSteps(cells[i], {50, 50}), 2);
    for (size_t j = 0; j < i; ++j) EXPECT_NE(cells[i], cells[j]);
  }
}

TEST(Simulation, ScoresEveryStepAndImproves) {
  StudyConfig config = SmallStudy("unused");
  auto truth = StudyMap(config, 0);
  ASSERT_TRUE(truth.ok());
  RunSpec spec;
  spec.agents = 2;
  SimulationOptions options;
  options.total_steps = 200;
  int sinks = 0;
  auto result = SimulateRun(spec, *truth, fields::ObstacleMask::None(40, 40), options, 1,
                            [&](int, int, const std::vector<double>&) { ++sinks; });
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  ASSERT_EQ(result->steps.size(), 100u);
  EXPECT_EQ(result->steps.back().cumulative, 200);
  EXPECT_EQ(sinks, 3);
  // 200 readings on a 40 × 40 field: the map is far better at the end than at the start.
  EXPECT_LT(result->steps.back().score.sse, 0.5 * result->steps[2].score.sse);
  EXPECT_GT(result->steps.back().score.ca[0], 0.6);
}

TEST(Simulation, CountsWhatAgentsDoInEachOthersWay) {
  StudyConfig config = SmallStudy("unused");
  auto truth = StudyMap(config, 0);
  ASSERT_TRUE(truth.ok());
  SimulationOptions options;
  options.total_steps = 200;
  for (planning::Strategy strategy :
       {planning::Strategy::kSbs, planning::Strategy::kPtp, planning::Strategy::kWander}) {
    RunSpec spec;
    spec.strategy = strategy;
    spec.agents = 4;
    auto result = SimulateRun(spec, *truth, fields::ObstacleMask::None(40, 40), options, 1, {});
    ASSERT_TRUE(result.ok()) << result.status().ToString();
    TeamEvents total;
    for (const StepMetrics& s : result->steps) {
      total.duplicate_samples += s.events.duplicate_samples;
      total.revisits += s.events.revisits;
      total.shared_goals += s.events.shared_goals;
      total.detours += s.events.detours;
      total.blocked += s.events.blocked;
    }
    // Every sample is a new cell, a duplicate of another agent's or a revisit of its own.
    EXPECT_EQ(result->distinct_cells + total.duplicate_samples + total.revisits, 200)
        << planning::StrategyName(strategy);
    if (strategy == planning::Strategy::kWander) {
      // Uninformed walkers on a small field cross each other's tracks.
      EXPECT_GT(total.duplicate_samples + total.revisits, 0);
    } else {
      EXPECT_EQ(total.shared_goals, 0) << planning::StrategyName(strategy);
      EXPECT_EQ(total.blocked, 0) << planning::StrategyName(strategy);
    }
  }
}

TEST(Study, WritesRunsCurvesTablesPlotsAndReport) {
  const fs::path out = TempDir("structure");
  StudyConfig config = SmallStudy(out.string());
  config.dump_dir = (out / "dump").string();
  size_t reports = 0;
  auto summary = RunStudy(config, [&](const StudyProgress& p) {
    ++reports;
    EXPECT_LE(p.done, p.total);
  });
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  EXPECT_EQ(summary->runs, config.runs.size() * 2);
  EXPECT_GT(reports, 1u);
  for (const RunSpec& spec : config.runs) {
    for (int m = 0; m < 2; ++m) {
      auto rows = ReadCsvFile(
          (out / "runs" / spec.Key() / ("map_00" + std::to_string(m) + ".csv")).string());
      ASSERT_TRUE(rows.ok()) << spec.Key();
      EXPECT_EQ(rows->rows.size(), static_cast<size_t>(60 / spec.agents));
    }
  }
  auto results = LoadResults(config);
  ASSERT_TRUE(results.ok());
  ASSERT_TRUE(WriteReport(*results, summary->wall_s).ok());
  auto table1 = ReadCsvFile((out / "table1.csv").string());
  ASSERT_TRUE(table1.ok());
  // Six metrics at three milestones, then five rates of agents in each other's way.
  EXPECT_EQ(table1->rows.size(), config.runs.size() * (3 * 6 + 5));
  auto table2 = ReadCsvFile((out / "table2.csv").string());
  ASSERT_TRUE(table2.ok());
  EXPECT_EQ(table2->rows.size(), 2u * 3 * 6);  // N = 1, 2 × milestones × metrics
  auto table3 = ReadCsvFile((out / "table3.csv").string());
  ASSERT_TRUE(table3.ok());
  EXPECT_EQ(table3->rows.size(), 1u * 3 * 6);  // 2 vs 1
  for (const char* file : {"report.md", "table1.md", "plots/compare_CA90.svg",
                           "plots/sse_sbs-n02-blocks.svg", "curves/sbs-n02-none.csv"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  const std::string report = Slurp(out / "report.md");
  EXPECT_NE(report.find("Table 1"), std::string::npos);
  EXPECT_NE(report.find("Table 2"), std::string::npos);
  EXPECT_NE(report.find("plots/ca_sbs-n02-none.svg"), std::string::npos);
  // A dump per run and milestone, with the truth beside the reconstruction.
  auto dump = ReadCsvFile((out / "dump" / "ptp-n02-none" / "map_001_t050.csv").string());
  ASSERT_TRUE(dump.ok()) << dump.status().ToString();
  EXPECT_EQ(dump->header, (std::vector<std::string>{"x", "y", "truth", "estimate"}));
  EXPECT_EQ(dump->rows.size(), 40u * 40u);
}

TEST(Study, IsDeterministicAndResumes) {
  const fs::path a = TempDir("first"), b = TempDir("second");
  StudyConfig config = SmallStudy(a.string());
  ASSERT_TRUE(RunStudy(config, nullptr).ok());
  config.out_dir = b.string();
  config.jobs = 1;  // a different schedule must not change a single number
  ASSERT_TRUE(RunStudy(config, nullptr).ok());
  for (const RunSpec& spec : config.runs) {
    for (const char* map : {"map_000.csv", "map_001.csv"}) {
      EXPECT_EQ(Slurp(a / "runs" / spec.Key() / map), Slurp(b / "runs" / spec.Key() / map))
          << spec.Key() << " " << map;
    }
  }
  // Kill-and-resume: one result missing, one cut short. Only those two are run again.
  const fs::path missing = b / "runs" / "sbs-n02-none" / "map_001.csv";
  const fs::path truncated = b / "runs" / "ptp-n01-none" / "map_000.csv";
  const std::string expected_missing = Slurp(missing), expected_truncated = Slurp(truncated);
  fs::remove(missing);
  {
    std::ofstream cut(truncated, std::ios::trunc);
    cut << expected_truncated.substr(0, expected_truncated.size() / 2);
  }
  auto resumed = RunStudy(config, nullptr);
  ASSERT_TRUE(resumed.ok());
  EXPECT_EQ(resumed->runs, 2u);
  EXPECT_EQ(resumed->resumed, config.runs.size() * 2 - 2);
  EXPECT_EQ(Slurp(missing), expected_missing);
  EXPECT_EQ(Slurp(truncated), expected_truncated);
  // A different study may not write into the same folder.
  config.seed = 4;
  auto other = RunStudy(config, nullptr);
  ASSERT_FALSE(other.ok());
  EXPECT_EQ(other.status().code(), Status::Code::kFailedPrecondition);
}

TEST(StudyConfig, PaperSetAndValidation) {
  const StudyConfig paper = StudyConfig::Paper();
  EXPECT_EQ(paper.maps, 100);
  EXPECT_EQ(paper.simulation.total_steps, 800);
  EXPECT_EQ(paper.runs.size(), 1u + 5 + 5 + 3);
  StudyConfig bad = paper;
  bad.runs[0].agents = 2;  // the spiral is single-agent
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  auto json = StudyConfig::FromJson(paper.ToJson());
  ASSERT_TRUE(json.ok()) << json.status().ToString();
  EXPECT_EQ(json->Fingerprint(), paper.Fingerprint());
  EXPECT_EQ(StudyConfig::Factorial({0, 1}, 0.01).size(), 32u);
  EXPECT_FALSE(StudyConfig::FromJson(nlohmann::json{{"maps", 3}}).ok());
  // The rules for keeping agents apart are part of the study.
  StudyConfig apart = paper;
  apart.simulation.team.partition_scope = planning::PartitionScope::kGoal;
  apart.simulation.team.separation_cells = 0;
  EXPECT_NE(apart.Fingerprint(), paper.Fingerprint());
  auto round_trip = StudyConfig::FromJson(apart.ToJson());
  ASSERT_TRUE(round_trip.ok()) << round_trip.status().ToString();
  EXPECT_EQ(round_trip->simulation.team.partition_scope, planning::PartitionScope::kGoal);
  EXPECT_EQ(round_trip->Fingerprint(), apart.Fingerprint());
  nlohmann::json wrong = paper.ToJson();
  wrong["team"]["partition_scope"] = "everywhere";
  EXPECT_FALSE(StudyConfig::FromJson(wrong).ok());
}

}  // namespace
}  // namespace bionic::study
