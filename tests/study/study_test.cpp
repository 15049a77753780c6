// A reduced study, end to end: structure of the outputs, determinism, resuming, dumps.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/csv.h"
#include "study/ablation.h"
#include "study/study_report.h"
#include "study/study_runner.h"
#include "support/file_contents.h"
#include "support/small_study.h"
#include "support/temp_dir.h"

namespace bionic::study {
namespace {

namespace fs = std::filesystem;

using testing::Slurp;

StudyConfig SmallStudy(const std::string& out) {
  StudyConfig config =
      testing::SmallStudyOf({.strategies = {"spiral", "ptp", "sbs", "wander"}}, out);
  RunSpec obstacles;
  obstacles.agents = 2;
  obstacles.obstacles = "blocks";
  config.runs.push_back(obstacles);
  return config;
}

// Map `index` of the small study: the truth its runs are scored against.
StatusOr<fields::Field> SmallTruth(int index) { return StudyMap(SmallStudy("unused"), index); }

// A simulation of `total_steps` steps over all agents, otherwise as the defaults.
SimulationOptions Budget(int total_steps) {
  SimulationOptions options;
  options.total_steps = total_steps;
  return options;
}

// The small study's maps without obstacles.
fields::ObstacleMask Open() { return fields::ObstacleMask::None(40, 40); }

TEST(Simulation, MilestonesAndStartCells) {
  EXPECT_EQ(MilestoneStep(25, 800, 1), 200);
  EXPECT_EQ(MilestoneStep(25, 800, 16), 13);  // 12.5 steps: the first reaching 200
  EXPECT_EQ(MilestoneStep(100, 800, 16), 50);
  EXPECT_EQ(MilestoneStep(50, 800, 8), 50);
  const fields::ObstacleMask mask = fields::ObstacleMask::None(100, 100);
  const std::vector<search::Cell> cells = search::CentreCells(mask, 16);
  ASSERT_EQ(cells.size(), 16u);
  EXPECT_EQ(cells.front(), (search::Cell{50, 50}));
  for (size_t i = 0; i < cells.size(); ++i) {
    EXPECT_LE(search::ChebyshevSteps(cells[i], {50, 50}), 2);
    for (size_t j = 0; j < i; ++j) EXPECT_NE(cells[i], cells[j]);
  }
}

TEST(Simulation, ScoresEveryStepAndImproves) {
  auto truth = SmallTruth(0);
  ASSERT_TRUE(truth.ok());
  RunSpec spec;
  spec.agents = 2;
  SimulationOptions options = Budget(200);
  int sinks = 0;
  auto result = SimulateRun(spec, *truth, Open(), options, 1,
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
  auto truth = SmallTruth(0);
  ASSERT_TRUE(truth.ok());
  SimulationOptions options = Budget(200);
  for (const std::string strategy : {"sbs", "ptp", "wander"}) {
    RunSpec spec;
    spec.strategy = strategy;
    spec.agents = 4;
    auto result = SimulateRun(spec, *truth, Open(), options, 1, {});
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
    EXPECT_EQ(result->distinct_cells + total.duplicate_samples + total.revisits, 200) << strategy;
    if (strategy == "wander") {
      // Uninformed walkers on a small field cross each other's tracks.
      EXPECT_GT(total.duplicate_samples + total.revisits, 0);
    } else {
      EXPECT_EQ(total.shared_goals, 0) << strategy;
      EXPECT_EQ(total.blocked, 0) << strategy;
    }
  }
}

TEST(Study, WritesRunsCurvesTablesPlotsAndReport) {
  const fs::path out = bionic::testing::TestTempDir("bionic_study_structure");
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
  EXPECT_NE(report.find("planar trend"), std::string::npos);
  // Lockstep time: Algorithm 1 krigs once per step, and the report says so.
  EXPECT_NE(report.find("refitted once per time step, with all of the step's readings"),
            std::string::npos);
  EXPECT_NE(report.find("bootstrap 95 %"), std::string::npos);
  EXPECT_NE(report.find("Table 2 reversed"), std::string::npos);
  // Any other strategy of the study is tested against SBS as PtP is, both ways.
  EXPECT_NE(report.find("Table 2 against Wander"), std::string::npos);
  for (const char* file : {"table2_wander.csv", "table2_wander_reverse.csv"}) {
    auto against = ReadCsvFile((out / file).string());
    ASSERT_TRUE(against.ok()) << file;
    EXPECT_EQ(against->rows.size(), 2u * 3 * 6) << file;  // N = 1, 2 × milestones × metrics
  }
  // Every test of Tables 2 and 3 in both directions by Welch, Student and paired tests.
  auto all_tests = ReadCsvFile((out / "tests_all.csv").string());
  ASSERT_TRUE(all_tests.ok());
  EXPECT_EQ(all_tests->rows.size(), (2u * 3 * 6 + 1u * 3 * 6) * 2 * 3);
  auto ci = ReadCsvFile((out / "table1_ci.csv").string());
  ASSERT_TRUE(ci.ok());
  EXPECT_EQ(ci->rows.size(), config.runs.size() * 3 * 6);
  for (const auto& row : ci->rows) {
    EXPECT_LE(std::stod(row[5]), std::stod(row[4]) + 1e-12);  // low ≤ mean ≤ high
    EXPECT_GE(std::stod(row[6]), std::stod(row[4]) - 1e-12);
  }
  auto trend = ReadCsvFile((out / "fields.csv").string());
  ASSERT_TRUE(trend.ok());
  ASSERT_EQ(trend->rows.size(), 2u);
  auto map0 = StudyMap(config, 0);
  EXPECT_NEAR(std::stod(trend->rows[0][1]), fields::PlanarTrendShare(*map0), 1e-8);
  EXPECT_NE(report.find("Table 2"), std::string::npos);
  EXPECT_NE(report.find("plots/ca_sbs-n02-none.svg"), std::string::npos);
  // A dump per run and milestone, with the truth beside the reconstruction.
  auto dump = ReadCsvFile((out / "dump" / "ptp-n02-none" / "map_001_t050.csv").string());
  ASSERT_TRUE(dump.ok()) << dump.status().ToString();
  EXPECT_EQ(dump->header, (std::vector<std::string>{"x", "y", "truth", "estimate"}));
  EXPECT_EQ(dump->rows.size(), 40u * 40u);
}

TEST(Study, IsDeterministicAndResumes) {
  const fs::path a = bionic::testing::TestTempDir("bionic_study_first"),
                 b = bionic::testing::TestTempDir("bionic_study_second");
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

TEST(Simulation, AsynchronousTimeKeepsTheBudgetAndRows) {
  auto truth = SmallTruth(0);
  ASSERT_TRUE(truth.ok());
  SimulationOptions lockstep = Budget(120);
  SimulationOptions async = lockstep;
  async.time = TimeModel::kAsync;
  RunSpec one;
  one.agents = 1;
  // One agent has nobody to wait for: both models are the same run.
  auto a1 = SimulateRun(one, *truth, Open(), lockstep, 3, {});
  auto b1 = SimulateRun(one, *truth, Open(), async, 3, {});
  ASSERT_TRUE(a1.ok() && b1.ok());
  ASSERT_EQ(a1->steps.size(), b1->steps.size());
  for (size_t s = 0; s < a1->steps.size(); ++s) {
    EXPECT_EQ(a1->steps[s].score.ca, b1->steps[s].score.ca);
    EXPECT_EQ(a1->steps[s].score.sse, b1->steps[s].score.sse);
  }
  RunSpec four;
  four.agents = 4;
  auto a4 = SimulateRun(four, *truth, Open(), lockstep, 3, {});
  int sinks = 0;
  auto b4 = SimulateRun(four, *truth, Open(), async, 3,
                        [&](int, int cumulative, const std::vector<double>&) {
                          EXPECT_EQ(cumulative % 4, 0);
                          ++sinks;
                        });
  auto c4 = SimulateRun(four, *truth, Open(), async, 3, {});
  ASSERT_TRUE(a4.ok() && b4.ok() && c4.ok()) << b4.status().ToString();
  ASSERT_EQ(b4->steps.size(), 30u);
  EXPECT_EQ(sinks, 3);
  TeamEvents total;
  bool differs = false;
  for (size_t s = 0; s < b4->steps.size(); ++s) {
    EXPECT_EQ(b4->steps[s].cumulative, 4 * static_cast<int>(s + 1));
    total.duplicate_samples += b4->steps[s].events.duplicate_samples;
    total.revisits += b4->steps[s].events.revisits;
    EXPECT_EQ(b4->steps[s].score.sse, c4->steps[s].score.sse);  // seeded
    differs |= b4->steps[s].score.sse != a4->steps[s].score.sse;
  }
  EXPECT_EQ(b4->distinct_cells + total.duplicate_samples + total.revisits, 120);
  EXPECT_TRUE(differs);  // agents at their own pace plan from other maps

  // Lockstep time krigs once per time step (Algorithm 1): one fit for every step that brought a
  // new cell. Async time fits after every new reading.
  int steps_with_news = 0;
  for (const StepMetrics& m : a4->steps) {
    steps_with_news += m.events.duplicate_samples + m.events.revisits < 4;
  }
  EXPECT_EQ(a4->variogram_fits, steps_with_news);
  EXPECT_LT(a4->variogram_fits, a4->distinct_cells);
  EXPECT_EQ(b4->variogram_fits, b4->distinct_cells);
  EXPECT_EQ(a1->variogram_fits, a1->distinct_cells);
}

TEST(Simulation, OwnThresholdAndSquareSpiralChangeWhatTheyShould) {
  auto truth = SmallTruth(1);
  ASSERT_TRUE(truth.ok());
  SimulationOptions options = Budget(100);
  RunSpec spiral;
  spiral.strategy = "spiral";
  auto inscribed = SimulateRun(spiral, *truth, Open(), options, 1, {});
  options.spiral_whole_square = true;
  auto square = SimulateRun(spiral, *truth, Open(), options, 1, {});
  options.ca_threshold = metrics::CaThreshold::kOwn;
  auto own = SimulateRun(spiral, *truth, Open(), options, 1, {});
  ASSERT_TRUE(inscribed.ok() && square.ok() && own.ok());
  EXPECT_NE(inscribed->steps.back().score.sse, square->steps.back().score.sse);
  // The threshold changes CA, never the map.
  EXPECT_EQ(square->steps.back().score.sse, own->steps.back().score.sse);
  EXPECT_NE(square->steps.back().score.ca, own->steps.back().score.ca);
}

TEST(StudyConfig, SwitchesRoundTripAndOnlyNonDefaultsEnterTheFingerprint) {
  StudyConfig config = StudyConfig::PaperFirstReadings();
  const nlohmann::json plain = config.Fingerprint();
  for (const char* key :
       {"field_generator", "ca_threshold", "spiral", "start", "time", "goal_weight", "ptp_route"}) {
    EXPECT_FALSE(plain.contains(key)) << key;
  }
  config.field_generator = "window";
  config.window_factor = 3;
  config.simulation.ca_threshold = metrics::CaThreshold::kOwn;
  config.simulation.spiral_whole_square = true;
  config.simulation.start = *search::StartRule::Parse("file:/tmp/starts.csv");
  config.simulation.goal_weight = *search::GoalWeightRule::Parse("table:1=10,4=3");
  config.simulation.ptp_route = search::PtpRoute::kLine;
  config.simulation.time = TimeModel::kAsync;
  config.simulation.speed_spread = 0.2;
  auto back = StudyConfig::FromJson(config.ToJson());
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->Fingerprint(), config.Fingerprint());
  EXPECT_EQ(back->FieldOptions().window_factor, 3);
  EXPECT_EQ(back->simulation.start.kind, search::StartKind::kFile);
  EXPECT_EQ(back->simulation.start.file, "/tmp/starts.csv");
  EXPECT_EQ(back->simulation.goal_weight.For(8), 3.0);
  EXPECT_EQ(back->simulation.ptp_route, search::PtpRoute::kLine);
  for (const char* key : {"start", "goal_weight", "ptp_route"}) {
    EXPECT_TRUE(config.Fingerprint().contains(key)) << key;
  }
  // "tuned" is recorded with the table this build holds, so a study run with another table is
  // not resumed as the same study.
  config.simulation.goal_weight = search::GoalWeightRule{};
  EXPECT_EQ(config.Fingerprint().value("goal_weight", ""), "tuned");
  EXPECT_EQ(config.Fingerprint().value("goal_weight_table", "").rfind("table:1=", 0), 0u);
  // The rule sets no weight in a study whose every run has its own: it stays out.
  StudyConfig factorial = config;
  factorial.runs = StudyConfig::Factorial({1, 10}, 0.01);
  EXPECT_FALSE(factorial.Fingerprint().contains("goal_weight"));
  EXPECT_EQ(back->simulation.speed_spread, 0.2);
  nlohmann::json bad = config.ToJson();
  bad["time"] = "sometimes";
  EXPECT_FALSE(StudyConfig::FromJson(bad).ok());
  bad = config.ToJson();
  bad["field_generator"] = "perlin";
  EXPECT_FALSE(StudyConfig::FromJson(bad).ok());
  bad = config.ToJson();
  bad["start"] = "corner";
  EXPECT_FALSE(StudyConfig::FromJson(bad).ok());
}

TEST(StudyConfig, KrigingPerStepEntersTheFingerprintOnlyWhereItCanChangeARun) {
  StudyConfig config = StudyConfig::PaperFirstReadings();
  EXPECT_EQ(config.simulation.lockstep_kriging, LockstepKriging::kPerStep);
  EXPECT_EQ(config.Fingerprint().at("lockstep_kriging"), "step");
  // Per reading is how studies were recorded before the switch: their record stays valid.
  config.simulation.lockstep_kriging = LockstepKriging::kPerReading;
  EXPECT_FALSE(config.Fingerprint().contains("lockstep_kriging"));
  auto back = StudyConfig::FromJson(config.ToJson());
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->simulation.lockstep_kriging, LockstepKriging::kPerReading);
  // A file that does not name it gets the default.
  nlohmann::json unnamed = config.ToJson();
  unnamed.erase("lockstep_kriging");
  auto defaulted = StudyConfig::FromJson(unnamed);
  ASSERT_TRUE(defaulted.ok()) << defaulted.status().ToString();
  EXPECT_EQ(defaulted->simulation.lockstep_kriging, LockstepKriging::kPerStep);
  unnamed["lockstep_kriging"] = "sometimes";
  EXPECT_FALSE(StudyConfig::FromJson(unnamed).ok());
  // One agent, or async time: a step is one reading, so the factorial's record is unchanged.
  StudyConfig factorial;
  factorial.runs = StudyConfig::Factorial({0, 1}, 0.01);
  EXPECT_FALSE(factorial.Fingerprint().contains("lockstep_kriging"));
  StudyConfig async = StudyConfig::PaperFirstReadings();
  async.simulation.time = TimeModel::kAsync;
  EXPECT_FALSE(async.Fingerprint().contains("lockstep_kriging"));
}

TEST(Study, AblationWritesAClaimsTableAndReusesWhatAChangeCannotAlter) {
  const fs::path out = bionic::testing::TestTempDir("bionic_study_ablation");
  StudyConfig base = StudyConfig::PaperFirstReadings();
  base.maps = 2;
  base.width = 32;
  base.height = 32;
  base.simulation.total_steps = 64;
  base.jobs = 2;
  base.out_dir = out.string();
  ASSERT_TRUE(RunAblation(base, AblationSet::kReadings, false, nullptr).ok());
  const std::string claims = Slurp(out / "claims.md");
  for (const AblationVariant& v : AblationVariants()) {
    EXPECT_NE(claims.find("| " + v.name + " |"), std::string::npos) << v.name;
    EXPECT_TRUE(fs::exists(out / v.name / "report.md")) << v.name;
  }
  for (const Claim& claim : PaperClaims()) {
    EXPECT_NE(claims.find("| " + claim.id + " "), std::string::npos) << claim.id;
  }
  EXPECT_GE(PaperClaims().size(), 10u);
  EXPECT_NE(claims.find("| reproduced |"), std::string::npos);
  // Means come with their bootstrap intervals.
  const size_t c4 = claims.find("| C4 ");
  ASSERT_NE(c4, std::string::npos);
  EXPECT_NE(claims.substr(c4, claims.find('\n', c4) - c4).find(" ["), std::string::npos);
  // The square spiral cannot alter SBS: its runs are the base's; the spiral's are not.
  EXPECT_EQ(Slurp(out / "spiral-square" / "runs" / "sbs-n04-none" / "map_001.csv"),
            Slurp(out / "base" / "runs" / "sbs-n04-none" / "map_001.csv"));
  EXPECT_NE(Slurp(out / "spiral-square" / "runs" / "spiral-n01-none" / "map_001.csv"),
            Slurp(out / "base" / "runs" / "spiral-n01-none" / "map_001.csv"));
  // The own threshold changes CA only: the same SSE as the base, run by run.
  auto own = ReadCsvFile((out / "ca-own" / "runs" / "ptp-n02-none" / "map_000.csv").string());
  auto first = ReadCsvFile((out / "base" / "runs" / "ptp-n02-none" / "map_000.csv").string());
  ASSERT_TRUE(own.ok() && first.ok());
  ASSERT_EQ(own->rows.size(), first->rows.size());
  for (size_t i = 0; i < own->rows.size(); ++i) EXPECT_EQ(own->rows[i][7], first->rows[i][7]);
  // Resumable: a second invocation finds every run and writes the same table.
  const auto before =
      fs::last_write_time(out / "faithful" / "runs" / "sbs-n01-none" / "map_000.csv");
  ASSERT_TRUE(RunAblation(base, AblationSet::kReadings, false, nullptr).ok());
  EXPECT_EQ(fs::last_write_time(out / "faithful" / "runs" / "sbs-n01-none" / "map_000.csv"),
            before);
  EXPECT_EQ(Slurp(out / "claims.md"), claims);
}

TEST(Study, TheTeamAblationVariesTheTeamsReadingsFromThePapersOnes) {
  const StudyConfig base = AblationBase(AblationSet::kTeam);
  EXPECT_EQ(base.simulation.goal_weight.kind, search::GoalWeightRule::Kind::kPaper);
  EXPECT_EQ(base.simulation.start.kind, search::StartKind::kCentre);
  EXPECT_EQ(base.field_generator, StudyConfig::Paper().field_generator);
  std::map<std::string, StudyConfig> variants;
  for (const AblationVariant& v : AblationVariants(AblationSet::kTeam)) {
    variants.emplace(v.name, VariantConfig(base, v));
  }
  ASSERT_TRUE(variants.count("ring-tuned") && variants.count("ptp-line") &&
              variants.count("hurst-0.5") && variants.count("start-spread"));
  EXPECT_EQ(variants.at("ring-tuned").simulation.start.Name(), "ring:20");
  EXPECT_EQ(variants.at("ring-tuned").simulation.goal_weight.Name(), "tuned");
  // --paper's team readings are one of the variants.
  ASSERT_TRUE(variants.count("spread-tuned"));
  EXPECT_EQ(variants.at("spread-tuned").simulation.start.Name(),
            StudyConfig::Paper().simulation.start.Name());
  EXPECT_EQ(variants.at("spread-tuned").simulation.goal_weight.Name(),
            StudyConfig::Paper().simulation.goal_weight.Name());
  EXPECT_EQ(variants.at("ptp-line").simulation.ptp_route, search::PtpRoute::kLine);
  EXPECT_EQ(variants.at("hurst-0.5").hurst, 0.5);
  for (const auto& [name, config] : variants) {
    EXPECT_EQ(config.out_dir, (fs::path(base.out_dir) / name).string());
    if (name != "base") {
      EXPECT_NE(config.Fingerprint(), base.Fingerprint()) << name;
    }
  }
}

TEST(StudyConfig, PaperSetAndValidation) {
  const StudyConfig paper = StudyConfig::Paper();
  EXPECT_EQ(paper.maps, 100);
  // The readings chosen from the ablation (docs/study.md); the first ones stay a flag away.
  EXPECT_EQ(paper.field_generator, "window");
  EXPECT_EQ(paper.FieldOptions().window_factor, 4);
  EXPECT_EQ(paper.simulation.ca_threshold, metrics::CaThreshold::kOwn);
  EXPECT_TRUE(paper.simulation.spiral_whole_square);
  EXPECT_EQ(paper.simulation.start.Name(), "spread");
  EXPECT_EQ(paper.simulation.goal_weight.kind, search::GoalWeightRule::Kind::kTuned);
  EXPECT_EQ(paper.simulation.ptp_route, search::PtpRoute::kLine);
  EXPECT_EQ(paper.simulation.time, TimeModel::kLockstep);
  EXPECT_EQ(paper.simulation.rebuild_tolerance, 0.05);
  EXPECT_EQ(paper.runs.size(), StudyConfig::PaperFirstReadings().runs.size());
  EXPECT_NE(paper.Fingerprint(), StudyConfig::PaperFirstReadings().Fingerprint());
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
  apart.simulation.team.partition_scope = search::PartitionScope::kGoal;
  apart.simulation.team.separation_cells = 0;
  EXPECT_NE(apart.Fingerprint(), paper.Fingerprint());
  auto round_trip = StudyConfig::FromJson(apart.ToJson());
  ASSERT_TRUE(round_trip.ok()) << round_trip.status().ToString();
  EXPECT_EQ(round_trip->simulation.team.partition_scope, search::PartitionScope::kGoal);
  EXPECT_EQ(round_trip->Fingerprint(), apart.Fingerprint());
  nlohmann::json wrong = paper.ToJson();
  wrong["team"]["partition_scope"] = "everywhere";
  EXPECT_FALSE(StudyConfig::FromJson(wrong).ok());
}

}  // namespace
}  // namespace bionic::study
