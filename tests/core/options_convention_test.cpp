// The options convention: OptionsCheck's messages, and the IsValid of options structs that take
// their values from people (flags, the gateway's configuration): defaults pass, and a bad field
// is named as "<Struct>.<field>". layout.options_convention checks that every options struct
// has an IsValid; these check what a few of them say.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

// Eigen's headers before httplib's: resolv.h, which httplib includes, defines a macro `_res`.
#include "bench/kriging_bench.h"

#include "analysis/field_analysis.h"
#include "bench/flood_bench.h"
#include "bench/gateway_bench.h"
#include "bench/latency_bench.h"
#include "bench/planner_bench.h"
#include "bench/season_bench.h"
#include "core/options_check.h"
#include "gateway/connection_stream.h"
#include "gateway/field_shape.h"
#include "gateway/gateway_service.h"
#include "gateway/http_api.h"
#include "gateway/rate_limiter.h"
#include "gateway/registry.h"
#include "launcher/service_probe.h"
#include "launcher/up.h"
#include "recorder/recorder.h"
#include "recorder/replay.h"
#include "search/strategies/coverage_design.h"
#include "study/comparisons.h"
#include "study/dry_run.h"

namespace bionic {
namespace {

TEST(OptionsCheck, NamesTheStructTheFieldTheRuleAndTheValue) {
  std::string error;
  EXPECT_FALSE(OptionsCheck("DemoOptions", &error).Range("agents", 65, 1, 64).ok());
  EXPECT_EQ(error, "DemoOptions.agents must be between 1 and 64 (got 65)");
  EXPECT_FALSE(OptionsCheck("X", &error).Positive("rate_per_s", -0.5).ok());
  EXPECT_EQ(error, "X.rate_per_s must be > 0 (got -0.5)");
  EXPECT_FALSE(OptionsCheck("X", &error).AtLeast("burst", 0, 1).ok());
  EXPECT_EQ(error, "X.burst must be at least 1 (got 0)");
  EXPECT_FALSE(OptionsCheck("X", &error).NonEmpty("store_path", "").ok());
  EXPECT_EQ(error, "X.store_path must not be empty");
}

TEST(OptionsCheck, TheFirstFailureIsTheOneReportedAndNanFailsEveryNumericRule) {
  std::string error;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(OptionsCheck("X", &error).Positive("a", nan).Positive("b", -1).ok());
  EXPECT_EQ(error, "X.a must be > 0 (got nan)");
  EXPECT_FALSE(OptionsCheck("X", &error).Range("a", nan, 0, 1).ok());
  EXPECT_FALSE(OptionsCheck("X", &error).AtLeast("a", nan, 0).ok());
  EXPECT_TRUE(OptionsCheck("X", &error).Range("a", 1, 1, 1).AtLeast("b", 0, 0).ok());
  EXPECT_FALSE(OptionsCheck("X", nullptr).Positive("a", 0).ok()) << "a null error is allowed";
}

// Default options are valid; `broken` with one field set wrong is refused naming that field.
template <typename Options, typename Break>
void ExpectNamed(const char* expected_prefix, Break set_wrong) {
  std::string error;
  Options options;
  EXPECT_TRUE(options.IsValid(&error)) << expected_prefix << ": " << error;
  set_wrong(options);
  error.clear();
  EXPECT_FALSE(options.IsValid(&error)) << expected_prefix;
  EXPECT_EQ(error.rfind(expected_prefix, 0), 0u) << error;
}

// `bionic bench kriging --session 0` skips the live session, as its help says.
TEST(OptionsConvention, ABenchOfKrigingWithoutItsLiveSessionIsValid) {
  bench::KrigingBenchOptions options;
  options.session_readings = 0;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
}

TEST(OptionsConvention, EachRefusesABadFieldByItsName) {
  ExpectNamed<gateway::RateOptions>("RateOptions.burst", [](auto& o) { o.burst = 0; });
  ExpectNamed<gateway::FieldShapeOptions>("FieldShapeOptions.nogo_overlap_share",
                                          [](auto& o) { o.nogo_overlap_share = 1; });
  ExpectNamed<gateway::ConnectionStreamOptions>("ConnectionStreamOptions.max_head_bytes",
                                                [](auto& o) { o.max_head_bytes = 10; });
  ExpectNamed<gateway::HttpApiOptions>("HttpApiOptions.port", [](auto& o) { o.port = 70000; });
  ExpectNamed<gateway::GatewayOptions>("GatewayOptions.worker_threads",
                                       [](auto& o) { o.worker_threads = 2; });
  ExpectNamed<launcher::ServiceProbeOptions>("ServiceProbeOptions.wait_s",
                                             [](auto& o) { o.wait_s = 0; });
  ExpectNamed<launcher::UpOptions>("UpOptions.https_port", [](auto& o) { o.https_port = -2; });
  ExpectNamed<bench::SeasonBenchOptions>("SeasonBenchOptions.ended", [](auto& o) { o.ended = {}; });
  ExpectNamed<bench::FloodBenchOptions>("FloodBenchOptions.flood_rate_per_s",
                                        [](auto& o) { o.flood_rate_per_s = 0; });
  ExpectNamed<bench::FloodBenchOptions>("FloodBenchOptions.alone_s",
                                        [](auto& o) { o.alone_s = -1; });
  ExpectNamed<bench::KrigingBenchOptions>("KrigingBenchOptions.sizes",
                                          [](auto& o) { o.sizes = {2}; });
  ExpectNamed<bench::KrigingBenchOptions>("KrigingBenchOptions.session_readings",
                                          [](auto& o) { o.session_readings = 2; });
  ExpectNamed<bench::GatewayBenchOptions>("GatewayBenchOptions.phones",
                                          [](auto& o) { o.phones = 0; });
  ExpectNamed<bench::LatencyBenchOptions>("LatencyBenchOptions.agents",
                                          [](auto& o) { o.agents = {0}; });
  ExpectNamed<bench::PlannerBenchOptions>("PlannerBenchOptions.steps",
                                          [](auto& o) { o.steps = 0; });
  ExpectNamed<search::CoverageDesignOptions>("CoverageDesignOptions.iterations",
                                             [](auto& o) { o.iterations = 0; });
  ExpectNamed<study::DryRunOptions>("DryRunOptions.jobs", [](auto& o) { o.jobs = -1; });
  ExpectNamed<study::TestOptions>("TestOptions.kind",
                                  [](auto& o) { o.kind = static_cast<study::TestKind>(9); });
}

TEST(OptionsConvention, OptionsThatNeedAValueSayWhichOneIsMissing) {
  std::string error;
  recorder::RecorderOptions recorder;
  EXPECT_FALSE(recorder.IsValid(&error));
  EXPECT_EQ(error, "RecorderOptions.store_path must not be empty");
  analysis::AnalyzeOptions analyze;
  analyze.store_path = "s.sqlite";
  EXPECT_FALSE(analyze.IsValid(&error));
  EXPECT_EQ(error, "AnalyzeOptions.sessions must name at least one session");
  recorder::ReplayOptions replay;
  replay.store_path = "s.sqlite";
  EXPECT_FALSE(replay.IsValid(&error));
  EXPECT_EQ(error, "ReplayOptions.session_id must not be empty");
  replay.session_id = "s1";
  replay.speed = -1;
  EXPECT_FALSE(replay.IsValid(&error));
  EXPECT_EQ(error, "ReplayOptions.speed must be at least 0 (got -1)");
  gateway::RegistryOptions registry;
  EXPECT_FALSE(registry.IsValid(&error));
  EXPECT_EQ(error, "RegistryOptions.join_key must not be empty");
  registry.join_key = "key";
  EXPECT_TRUE(registry.IsValid(&error)) << error;
}

TEST(OptionsConvention, TheRegistryStaysBelowTheDdsHistories) {
  std::string error;
  gateway::RegistryOptions registry;
  registry.join_key = "key";
  registry.max_sessions = 200;  // with 64 resident ended sessions: past SessionConfig's 256
  EXPECT_FALSE(registry.IsValid(&error));
  EXPECT_EQ(error.rfind("RegistryOptions.max_resident_ended must be between 0 and 56", 0), 0u)
      << error;
  registry.max_resident_ended = 56;
  EXPECT_TRUE(registry.IsValid(&error)) << error;
  registry.max_readings = 600000;
  EXPECT_FALSE(registry.IsValid(&error));
  EXPECT_EQ(error.rfind("RegistryOptions.max_readings must be between 1 and 500000", 0), 0u)
      << error;
}

}  // namespace
}  // namespace bionic
