// What reads the store back: `bionic replay` (republishing a recorded session into DDS) and
// `bionic analyze` (the paper's field analysis against a pooled ground truth).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "analysis/field_analysis.h"
#include "dds/participant.h"
#include "dds/wakeup.h"
#include "recorder/replay.h"
#include "services/test_session.h"
#include "store/session_store.h"
#include "support/dds_test_options.h"

namespace bionic {
namespace {

namespace fs = std::filesystem;
using testing::TestReading;
using testing::TestSpec;

constexpr int kDomainReplay = 129;

// A smooth field over the 20 × 20 test grid.
double FieldValue(int col, int row) {
  return 0.3 + 0.15 * std::sin(col / 4.0) * std::cos(row / 5.0);
}

// A store holding session `id` with `count` readings spread over the grid (deterministic).
std::string StoreWith(const std::string& name,
                      const std::vector<std::pair<std::string, int>>& sessions) {
  const fs::path path = fs::path(::testing::TempDir()) / (name + ".sqlite");
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path.string() + suffix);
  auto store = store::SessionStore::Open(path.string());
  EXPECT_TRUE(store.ok());
  int offset = 0;
  for (const auto& [id, count] : sessions) {
    const session::SessionSpec spec = TestSpec(id);
    EXPECT_TRUE(store->PutSession(session::ConfigFromSpec(spec)).ok());
    for (int k = 0; k < count; ++k) {
      const int col = (7 * (k + offset) + 3) % 20, row = (11 * (k + offset) + 5) % 20;
      const std::string agent = std::string("abc").substr(k % 3, 1);  // three agents
      msg::Measurement m = TestReading(spec, agent, k + 1, col, row, FieldValue(col, row));
      m.taken_unix_ms(1765760000000LL + 1000 * k);
      EXPECT_TRUE(store->PutReading(m, "writer", 1765760000000LL + 1000 * k).ok());
    }
    offset += count;
  }
  return path.string();
}

std::vector<std::vector<double>> ReadCsv(const fs::path& path, std::string* header) {
  std::ifstream in(path);
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(Replay, RepublishesEveryReadingOfASessionUnderANewId) {
  const std::string store = StoreWith("replay", {{"field-1", 12}});
  // The services' side: a reader of sessions and readings on the replay's domain.
  auto services =
      dds::Participant::Create(testing::TestDdsOptions(kDomainReplay, "replay-services"));
  ASSERT_TRUE(services.ok());
  auto configs = (*services)->CreateReader<msg::SessionConfig>();
  auto readings = (*services)->CreateReader<msg::Measurement>();
  ASSERT_TRUE(configs.ok() && readings.ok());
  dds::Wakeup wakeup;
  (*readings)->SetDataCallback(wakeup.Callback());

  auto replayer = dds::Participant::Create(testing::TestDdsOptions(kDomainReplay, "replay"));
  ASSERT_TRUE(replayer.ok());
  recorder::ReplayOptions options;
  options.store_path = store;
  options.session_id = "field-1";
  options.into_session = "field-1-again";
  options.speed = 0;  // as fast as possible
  std::ostringstream log;
  ASSERT_TRUE(recorder::RunReplay(
                  **replayer, options, [] { return false; }, log)
                  .ok())
      << log.str();

  std::map<std::string, msg::Measurement> received;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (received.size() < 12 && std::chrono::steady_clock::now() < until) {
    wakeup.Wait(std::chrono::milliseconds(200));
    for (auto& s : (*readings)->Take()) {
      if (s.meta.valid_data) received[s.data.measurement_id()] = s.data;
    }
  }
  ASSERT_EQ(received.size(), 12u);
  for (const auto& [id, m] : received) {
    EXPECT_EQ(m.session_id(), "field-1-again");
    EXPECT_EQ(m.source(), "replay");
    EXPECT_DOUBLE_EQ(m.value(), FieldValue(m.position().col(), m.position().row())) << id;
  }
  bool config_seen = false;
  for (auto& s : (*configs)->Take()) {
    config_seen = config_seen || (s.meta.valid_data && s.data.session_id() == "field-1-again");
  }
  EXPECT_TRUE(config_seen);

  options.session_id = "no-such-session";
  EXPECT_EQ(recorder::RunReplay(
                **replayer, options, [] { return false; }, log)
                .code(),
            Status::Code::kNotFound);
}

TEST(FieldAnalysis, ScoresEachSessionReadingByReadingAgainstThePooledTruth) {
  const std::string store = StoreWith("analyze", {{"morning", 40}, {"evening", 25}});
  const fs::path out = fs::path(::testing::TempDir()) / "bionic_analyze";
  fs::remove_all(out);
  analysis::AnalyzeOptions options;
  options.store_path = store;
  options.sessions = {"morning", "evening"};
  options.out_dir = out.string();
  options.leave_one_out = false;  // today's truth: pooled, each session included
  std::ostringstream log;
  ASSERT_TRUE(analysis::RunFieldAnalysis(options, log).ok()) << log.str();

  std::string header;
  auto truth = ReadCsv(out / "ground_truth.csv", &header);
  EXPECT_EQ(header, "x_m,y_m,truth,variance");
  EXPECT_EQ(truth.size(), 400u);
  for (const char* file : {"report.md", "ca90.svg", "sse.svg", "ground_truth.png"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  for (const auto& [session, count] :
       std::vector<std::pair<std::string, size_t>>{{"morning", 40}, {"evening", 25}}) {
    auto rows = ReadCsv(out / (session + ".csv"), &header);
    EXPECT_EQ(header, "reading,ca50,ca75,ca90,ca95,ca99,sse");
    ASSERT_EQ(rows.size(), count) << session;
    for (size_t i = 0; i < rows.size(); ++i) {
      EXPECT_EQ(rows[i][0], static_cast<double>(i + 1));
      for (size_t c = 1; c <= 5; ++c) {
        EXPECT_GE(rows[i][c], 0.0);
        EXPECT_LE(rows[i][c], 1.0);
      }
    }
    // More readings of the same field bring the map closer to the truth made from them all.
    EXPECT_LT(rows.back()[6], 0.5 * rows[2][6]) << session;
  }

  // One session alone is its own ground truth: its last map is nearly the truth.
  options.sessions = {"morning"};
  ASSERT_TRUE(analysis::RunFieldAnalysis(options, log).ok());
  auto alone = ReadCsv(out / "morning.csv", &header);
  ASSERT_EQ(alone.size(), 40u);
  EXPECT_GT(alone.back()[1], 0.95);  // CA50
  EXPECT_LT(alone.back()[6], 0.01 * alone[2][6]);

  options.sessions = {"morning", "nobody"};
  EXPECT_EQ(analysis::RunFieldAnalysis(options, log).code(), Status::Code::kNotFound);
  options.sessions = {};
  EXPECT_EQ(analysis::RunFieldAnalysis(options, log).code(), Status::Code::kInvalidArgument);
}

// A session of `count` readings on the test grid walked outward from (col0, row0) in a square
// spiral, three agents taking turns: the start strategies of the field experiment.
void PutWalk(store::SessionStore* store, const std::string& id, int col0, int row0, int count) {
  const session::SessionSpec spec = TestSpec(id);
  ASSERT_TRUE(store->PutSession(session::ConfigFromSpec(spec)).ok());
  std::vector<std::pair<int, int>> cells;
  std::vector<uint8_t> seen(400, 0);
  for (int radius = 0; static_cast<int>(cells.size()) < count && radius < 20; ++radius) {
    for (int dr = -radius; dr <= radius; ++dr) {
      for (int dc = -radius; dc <= radius; ++dc) {
        const int col = col0 + dc, row = row0 + dr;
        if (std::max(std::abs(dc), std::abs(dr)) != radius || col < 0 || row < 0 || col >= 20 ||
            row >= 20 || seen[row * 20 + col] || static_cast<int>(cells.size()) >= count) {
          continue;
        }
        seen[row * 20 + col] = 1;
        cells.emplace_back(col, row);
      }
    }
  }
  for (size_t k = 0; k < cells.size(); ++k) {
    const auto [col, row] = cells[k];
    msg::Measurement m = TestReading(spec, std::string("abc").substr(k % 3, 1),
                                     static_cast<uint32_t>(k + 1), col, row, FieldValue(col, row));
    m.taken_unix_ms(1765760000000LL + 1000 * static_cast<int64_t>(k));
    ASSERT_TRUE(store->PutReading(m, "writer", 1765760000000LL + 1000 * k).ok());
  }
}

TEST(FieldAnalysis, ThreeStartsAgainstLeaveOneOutTruthsWithMapsAfterKReadings) {
  const fs::path path = fs::path(::testing::TempDir()) / "analyze_starts.sqlite";
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path.string() + suffix);
  {
    auto store = store::SessionStore::Open(path.string());
    ASSERT_TRUE(store.ok());
    PutWalk(&*store, "centre", 10, 10, 60);
    PutWalk(&*store, "edges", 0, 19, 60);
    PutWalk(&*store, "corner", 19, 0, 30);
  }
  const fs::path out = fs::path(::testing::TempDir()) / "bionic_analyze_starts";
  fs::remove_all(out);
  analysis::AnalyzeOptions options;
  options.store_path = path.string();
  options.sessions = {"centre", "edges", "corner"};
  options.out_dir = out.string();
  options.starts = {{"centre", "centre"}, {"edges", "edges"}, {"corner", "user"}};
  options.map_after = 40;
  std::ostringstream log;
  ASSERT_TRUE(analysis::RunFieldAnalysis(options, log).ok()) << log.str();
  std::string header;
  for (const char* id : {"centre", "edges", "corner"}) {
    EXPECT_TRUE(fs::exists(out / (std::string(id) + "_after.png"))) << id;
    auto map = ReadCsv(out / (std::string(id) + "_after.csv"), &header);
    EXPECT_EQ(header, "x_m,y_m,estimate");
    EXPECT_EQ(map.size(), 400u) << id;
  }
  const std::string report = [&] {
    std::ifstream in(out / "report.md");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  EXPECT_NE(report.find("leave-one-out"), std::string::npos);
  EXPECT_NE(report.find("| centre | centre | 2.0 m | others (90) | 60 |"), std::string::npos)
      << report;
  EXPECT_NE(report.find("| corner | user | 2.0 m | others (120) | 30 |"), std::string::npos);
  EXPECT_NE(report.find("corner after 30 readings"), std::string::npos);  // fewer than K
  EXPECT_NE(report.find("centre after 40 readings"), std::string::npos);

  // Leave-one-out differs from the pooled truth, which includes the session scored.
  auto loo = ReadCsv(out / "centre.csv", &header);
  auto corner = ReadCsv(out / "corner.csv", &header);
  options.leave_one_out = false;
  ASSERT_TRUE(analysis::RunFieldAnalysis(options, log).ok());
  auto pooled = ReadCsv(out / "centre.csv", &header);
  ASSERT_EQ(loo.size(), 60u);
  ASSERT_EQ(pooled.size(), 60u);
  EXPECT_NE(loo.back()[6], pooled.back()[6]);
  ASSERT_EQ(corner.size(), 30u);
}

}  // namespace
}  // namespace bionic
