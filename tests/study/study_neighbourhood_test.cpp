// The study takes the live service's switch to a moving neighbourhood: a run past it is kriged
// locally, a run below it is the global engine's to the last bit, and the switch is part of the
// study's record only when it is not the default.
#include <gtest/gtest.h>

#include <filesystem>

#include "study/study_report.h"
#include "study/study_runner.h"
#include "support/file_contents.h"
#include "support/temp_dir.h"

namespace bionic::study {
namespace {

namespace fs = std::filesystem;

StudyConfig OneRun(const std::string& out) {
  StudyConfig config;
  config.maps = 1;
  config.seed = 5;
  config.width = 40;
  config.height = 40;
  config.simulation.total_steps = 240;
  config.runs = StudyConfig::CrossProduct({"sbs"}, {1}, {"none"});
  config.jobs = 1;
  config.out_dir = out;
  return config;
}

TEST(StudyConfig, TheNeighbourhoodSwitchEntersTheRecordOnlyWhenItIsNotTheDefault) {
  StudyConfig config = StudyConfig::Paper();
  EXPECT_FALSE(config.Fingerprint().contains("local_kriging"));
  EXPECT_EQ(config.ToJson().at("local_kriging").at("from_readings"), 2000);
  config.simulation.local_kriging.from_readings = 100;
  config.simulation.local_kriging.max_global_bytes = size_t{32} << 20;
  config.simulation.local_kriging.neighbourhood.nmax = 16;
  const nlohmann::json fingerprint = config.Fingerprint();
  ASSERT_TRUE(fingerprint.contains("local_kriging"));
  EXPECT_EQ(fingerprint.at("local_kriging"),
            (nlohmann::json{{"from_readings", 100}, {"max_global_mb", 32}, {"nmax", 16}}));
  auto back = StudyConfig::FromJson(config.ToJson());
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->Fingerprint(), fingerprint);
  EXPECT_EQ(back->simulation.local_kriging.neighbourhood.nmax, 16u);
  nlohmann::json bad = config.ToJson();
  bad["local_kriging"]["nmax"] = 0;
  EXPECT_FALSE(StudyConfig::FromJson(bad).ok());
}

TEST(Simulation, ARunPastTheSwitchIsKrigedLocallyAndTheSameBeforeIt) {
  const StudyConfig config = OneRun("unused");
  auto truth = StudyMap(config, 0);
  ASSERT_TRUE(truth.ok());
  const fields::ObstacleMask open = fields::ObstacleMask::None(40, 40);
  RunSpec spec;
  SimulationOptions global;
  global.total_steps = 240;
  SimulationOptions local = global;
  local.local_kriging.from_readings = 120;
  local.local_kriging.neighbourhood.nmax = 24;
  auto a = SimulateRun(spec, *truth, open, global, 1, {});
  auto b = SimulateRun(spec, *truth, open, local, 1, {});
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->steps.size(), 240u);
  ASSERT_EQ(b->steps.size(), 240u);
  // One agent, one reading a step: the first 119 steps are kriged globally in both runs.
  for (size_t i = 0; i < 119; ++i) {
    ASSERT_EQ(a->steps[i].score.sse, b->steps[i].score.sse) << "step " << i + 1;
  }
  EXPECT_NE(a->steps.back().score.sse, b->steps.back().score.sse);
  // A neighbourhood of 24 on a smooth field maps about as well as every reading.
  EXPECT_LT(b->steps.back().score.sse, 1.5 * a->steps.back().score.sse);
  EXPECT_LT(b->steps.back().score.sse, 0.5 * b->steps[20].score.sse);
}

TEST(Study, TheReportSaysWhenRunsAreKrigedInAMovingNeighbourhood) {
  const fs::path out = bionic::testing::TestTempDir("bionic_study_neighbourhood");
  StudyConfig config = OneRun(out.string());
  config.simulation.local_kriging.from_readings = 120;
  ASSERT_TRUE(RunStudy(config, [](const StudyProgress&) {}).ok());
  auto results = LoadResults(config);
  ASSERT_TRUE(results.ok()) << results.status().ToString();
  ASSERT_TRUE(WriteReport(*results, 1.0).ok());
  const std::string report = bionic::testing::Slurp(out / "report.md");
  EXPECT_NE(report.find("From 120 readings on, each cell is kriged from its 64 nearest locations"),
            std::string::npos);
  // Below the switch the report says nothing of it.
  config.simulation.local_kriging.from_readings = 2000;
  const fs::path plain = bionic::testing::TestTempDir("bionic_study_neighbourhood_plain");
  config.out_dir = plain.string();
  ASSERT_TRUE(RunStudy(config, [](const StudyProgress&) {}).ok());
  auto plain_results = LoadResults(config);
  ASSERT_TRUE(plain_results.ok());
  ASSERT_TRUE(WriteReport(*plain_results, 1.0).ok());
  EXPECT_EQ(bionic::testing::Slurp(plain / "report.md").find("nearest locations"),
            std::string::npos);
}

}  // namespace
}  // namespace bionic::study
