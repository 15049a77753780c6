// Sharding a study without a coordinator, merging the shards, and the dry-run estimate.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "study/dry_run.h"
#include "study/run_plan.h"
#include "study/run_store.h"
#include "study/study_report.h"
#include "study/study_runner.h"
#include "support/file_contents.h"
#include "support/small_study.h"
#include "support/temp_dir.h"

namespace bionic::study {
namespace {

namespace fs = std::filesystem;

using testing::Slurp;

StudyConfig TinyStudy(const std::string& out) {
  return testing::SmallStudyOf({.maps = 3, .seed = 11, .cells = 30, .total_steps = 40}, out);
}

// Every file under `root`, relative path → content.
std::map<std::string, std::string> Files(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    files[fs::relative(entry.path(), root).string()] = Slurp(entry.path());
  }
  return files;
}

TEST(Shard, ParsesIOverN) {
  auto s = ParseShard("3/16");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->index, 3);
  EXPECT_EQ(s->count, 16);
  EXPECT_EQ(s->ToString(), "3/16");
  EXPECT_EQ(ParseShard("0/4")->index, 0);
  EXPECT_TRUE(ParseShard("0/1")->IsWhole());
  for (const char* bad : {"4/4", "5/4", "0/0", "1/0", "3", "/4", "1/", "a/4", "1/4x", "-1/4",
                          "1/-4", "1/99999999999", " 1/4"}) {
    EXPECT_FALSE(ParseShard(bad).ok()) << bad;
  }
}

TEST(Shard, SplitsEveryRunOnceAndEvenly) {
  StudyConfig config = TinyStudy("unused");
  config.maps = 7;  // runs of one configuration do not divide evenly into the shards
  const std::vector<RunRef> all = StudyRuns(config);
  ASSERT_EQ(all.size(), config.runs.size() * 7);
  for (int n : {1, 2, 3, 4, 7, 16, 100}) {
    std::set<std::pair<size_t, int>> seen;
    size_t smallest = all.size(), largest = 0;
    for (int i = 0; i < n; ++i) {
      const std::vector<RunRef> mine = ShardRuns(config, {i, n});
      EXPECT_EQ(mine, ShardRuns(config, {i, n}));  // stable
      smallest = std::min(smallest, mine.size());
      largest = std::max(largest, mine.size());
      std::vector<int> per_config(config.runs.size(), 0);
      for (const RunRef& r : mine) {
        EXPECT_TRUE(seen.insert({r.config, r.map}).second) << "run in two shards";
        ++per_config[r.config];
      }
      // Each configuration's runs are spread over the shards to within one.
      for (int count : per_config) {
        EXPECT_GE(count, 7 / n) << i << "/" << n;
        EXPECT_LE(count, (7 + n - 1) / n) << i << "/" << n;
      }
    }
    EXPECT_EQ(seen.size(), all.size()) << n;
    EXPECT_LE(largest - smallest, 1u) << n;
  }
  // The split depends on the configuration and the shard only: a fixed example.
  const std::vector<RunRef> second = ShardRuns(config, {1, 4});
  ASSERT_GE(second.size(), 3u);
  EXPECT_EQ(second[0], (RunRef{0, 1}));
  EXPECT_EQ(second[1], (RunRef{0, 5}));
  EXPECT_EQ(second[2], (RunRef{1, 2}));
}

TEST(Shard, MergedShardsEqualOneProcess) {
  const fs::path whole = bionic::testing::TestTempDir("bionic_shard_whole"),
                 sharded = bionic::testing::TestTempDir("bionic_shard_sharded");
  StudyConfig config = TinyStudy(whole.string());
  auto single = RunStudy(config, nullptr);
  ASSERT_TRUE(single.ok()) << single.status().ToString();
  auto results = LoadResults(config);
  ASSERT_TRUE(results.ok());
  ASSERT_TRUE(WriteReport(*results, 0.0).ok());

  // Three shards at once into one folder, as array tasks on a shared filesystem would.
  config.out_dir = sharded.string();
  config.jobs = 1;
  std::vector<StatusOr<StudySummary>> summaries(3, Status::Unavailable("not run"));
  std::vector<std::thread> shards;
  for (int i = 0; i < 3; ++i) {
    shards.emplace_back([&, i] { summaries[i] = RunStudy(config, Shard{i, 3}, nullptr); });
  }
  for (std::thread& t : shards) t.join();
  size_t runs = 0;
  for (const auto& s : summaries) {
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    runs += s->runs;
  }
  EXPECT_EQ(runs, config.runs.size() * 3);
  // Rerunning a finished shard runs nothing.
  auto again = RunStudy(config, Shard{1, 3}, nullptr);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->runs, 0u);
  EXPECT_EQ(again->resumed, ShardRuns(config, {1, 3}).size());

  auto merged = LoadResults(config);
  ASSERT_TRUE(merged.ok());
  EXPECT_EQ(MissingRunCount(*merged), 0u);
  ASSERT_TRUE(WriteReport(*merged, 0.0).ok());
  const auto a = Files(whole), b = Files(sharded);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, content] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    if (name == "study.json") continue;  // records --jobs and --out
    EXPECT_EQ(content, b.at(name)) << name;
  }
  EXPECT_TRUE(a.count("table1.csv") && a.count("table2.csv") && a.count("report.md"));

  // One shard's runs lost: the merge says how many are missing, and the report says so.
  for (const RunRef& r : ShardRuns(config, {2, 3})) {
    fs::remove(RunStore(config.out_dir).PathFor(config.runs[r.config].Key(), r.map));
  }
  EXPECT_EQ(MissingRuns(config), ShardRuns(config, {2, 3}));
  auto partial = LoadResults(config);
  ASSERT_TRUE(partial.ok());
  EXPECT_EQ(MissingRunCount(*partial), ShardRuns(config, {2, 3}).size());
  ASSERT_TRUE(WriteReport(*partial, 0.0).ok());
  EXPECT_NE(Slurp(sharded / "report.md").find("**Incomplete:** 5 of 15 runs"), std::string::npos);
  EXPECT_NE(Slurp(sharded / "table1.csv"), a.at("table1.csv"));
}

TEST(Shard, ADifferentStudyIsRefusedBeforeMerging) {
  const fs::path out = bionic::testing::TestTempDir("bionic_shard_fingerprint");
  StudyConfig config = TinyStudy(out.string());
  config.maps = 1;
  ASSERT_TRUE(RunStudy(config, Shard{0, 2}, nullptr).ok());
  EXPECT_TRUE(CheckFingerprint(config).ok());
  StudyConfig other = config;
  other.seed = 12;
  EXPECT_EQ(CheckFingerprint(other).code(), Status::Code::kFailedPrecondition);
  EXPECT_EQ(RunStudy(other, Shard{1, 2}, nullptr).status().code(),
            Status::Code::kFailedPrecondition);
  // A folder that holds no study yet is no conflict, and checking writes nothing.
  other.out_dir = (out / "none").string();
  EXPECT_TRUE(CheckFingerprint(other).ok());
  EXPECT_FALSE(fs::exists(out / "none"));
}

TEST(DryRun, CountsRunsAndEstimatesTheirCostWithoutWriting) {
  // A folder that does not exist yet: the dry run must not make it.
  const fs::path out = bionic::testing::TestTempDir("bionic_shard_dry") / "study";
  StudyConfig config = TinyStudy(out.string());
  DryRunOptions options;
  options.sample_runs = 4;  // fewer than the 5 configurations: blocks of them
  options.shard = {1, 3};
  auto e = EstimateStudy(config, options);
  ASSERT_TRUE(e.ok()) << e.status().ToString();
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(e->configurations, 5u);
  EXPECT_EQ(e->runs, 15u);
  EXPECT_EQ(e->missing, 15u);
  EXPECT_EQ(e->sampled, 4u);
  EXPECT_EQ(e->shard_runs, 5u);
  EXPECT_GT(e->sample_cpu_s, 0.0);
  EXPECT_LE(e->run_cpu_min_s, e->run_cpu_max_s);
  // Every run is charged its block's cost: the study is about 15 sampled runs' worth.
  EXPECT_GT(e->study_cpu_h, 15 * e->run_cpu_min_s / 3600);
  EXPECT_LT(e->study_cpu_h, 15 * e->run_cpu_max_s / 3600 + 3 * e->map_cpu_s / 3600 + 1e-12);
  EXPECT_NEAR(e->missing_cpu_h, e->study_cpu_h, 1e-12);
  EXPECT_GT(e->shard_missing_cpu_h, 0.0);
  EXPECT_LT(e->shard_missing_cpu_h, e->study_cpu_h);

  // More samples than configurations: one sample per configuration and map, charged exactly.
  options.sample_runs = 10;
  auto per_config = EstimateStudy(config, options);
  ASSERT_TRUE(per_config.ok());
  EXPECT_EQ(per_config->sampled, 10u);  // two runs of each of the 5 configurations

  // Runs already done are no longer charged to what remains.
  ASSERT_TRUE(RunStudy(config, Shard{0, 3}, nullptr).ok());
  auto later = EstimateStudy(config, options);
  ASSERT_TRUE(later.ok());
  EXPECT_EQ(later->missing, 10u);
  EXPECT_EQ(later->shard_missing, 5u);
  EXPECT_LT(later->missing_cpu_h, later->study_cpu_h);
  const std::string text = FormatEstimate(*later, options.shard);
  EXPECT_NE(text.find("5 configurations × 3 maps = 15 runs; 10 not yet run"), std::string::npos)
      << text;
  EXPECT_NE(text.find("shard 1/3: 5 runs, 5 not yet run"), std::string::npos) << text;
}

}  // namespace
}  // namespace bionic::study
