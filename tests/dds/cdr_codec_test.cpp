// Stored samples decode after their type gained trailing fields (dds/cdr_codec.h), and name
// the strategy they were stored with (dds/strategy_field.h).
#include "dds/cdr_codec.h"

#include <gtest/gtest.h>

#include "dds/strategy_field.h"

namespace bionic::dds {
namespace {

TEST(CdrCodec, AMessageStoredBeforeItsTypeGrewDecodesWithTheNewFieldsEmpty) {
  msg::SessionConfig config;
  config.session_id("s-1");
  config.revision(3);
  config.width_cells(15);
  config.height_cells(15);
  config.variogram_model("spherical");
  const std::vector<uint8_t> now = ToCdr(config);
  // The type before `start`, `start_team_size` and `strategy`: the same bytes without the two
  // empty strings (4 bytes of length and 1 of terminator each, 3 of padding after the first)
  // and the number between them.
  const std::vector<uint8_t> before(now.begin(), now.end() - 17);
  {
    // As it is, the type support refuses it: the padding is what makes it readable.
    TopicTraits<msg::SessionConfig>::PubSubType type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(before.size()));
    std::copy(before.begin(), before.end(), payload.data);
    payload.length = static_cast<uint32_t>(before.size());
    msg::SessionConfig plain;
    EXPECT_FALSE(type.deserialize(&payload, &plain));
  }
  StatusOr<msg::SessionConfig> decoded = FromCdr<msg::SessionConfig>(before);
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  EXPECT_EQ(decoded->session_id(), "s-1");
  EXPECT_EQ(decoded->revision(), 3u);
  EXPECT_EQ(decoded->variogram_model(), "spherical");
  EXPECT_EQ(decoded->start(), "");
  EXPECT_EQ(decoded->start_team_size(), 0u);
  // A goal stored before `start_spot` and `strategy` (1 byte, 2 of padding, an empty string).
  msg::GoalAssignment goal;
  goal.session_id("s-1");
  goal.agent_id("a");
  goal.seq(7);
  goal.finished(true);
  const std::vector<uint8_t> goal_now = ToCdr(goal);
  const std::vector<uint8_t> goal_before(goal_now.begin(), goal_now.end() - 8);
  StatusOr<msg::GoalAssignment> old_goal = FromCdr<msg::GoalAssignment>(goal_before);
  ASSERT_TRUE(old_goal.ok()) << old_goal.status().ToString();
  EXPECT_EQ(old_goal->seq(), 7u);
  EXPECT_TRUE(old_goal->finished());
  EXPECT_FALSE(old_goal->start_spot());
  // Whole messages decode as they are; nothing decodes from nothing or from a cut-off header.
  EXPECT_EQ(FromCdr<msg::SessionConfig>(now)->session_id(), "s-1");
  EXPECT_FALSE(FromCdr<msg::SessionConfig>({}).ok());
}

// Sessions and goals stored before strategies had names carry the legacy enum only; they read
// as the strategy it numbered, and new messages name theirs with the legacy field to match.
TEST(CdrCodec, AStrategyStoredAsTheLegacyEnumReadsByItsName) {
  msg::SessionConfig config;
  config.session_id("s-1");
  config.legacy_strategy(msg::LEGACY_STRATEGY_PTP);
  const std::vector<uint8_t> now = ToCdr(config);
  const std::vector<uint8_t> before(now.begin(), now.end() - 5);  // no `strategy` string
  StatusOr<msg::SessionConfig> old = FromCdr<msg::SessionConfig>(before);
  ASSERT_TRUE(old.ok()) << old.status().ToString();
  EXPECT_EQ(old->strategy(), "");
  EXPECT_EQ(StrategyOf(*old), "ptp");

  msg::GoalAssignment goal;
  goal.legacy_strategy(msg::LEGACY_STRATEGY_SPIRAL);
  const std::vector<uint8_t> goal_now = ToCdr(goal);
  StatusOr<msg::GoalAssignment> old_goal =
      FromCdr<msg::GoalAssignment>({goal_now.begin(), goal_now.end() - 5});
  ASSERT_TRUE(old_goal.ok()) << old_goal.status().ToString();
  EXPECT_EQ(StrategyOf(*old_goal), "spiral");

  SetStrategy("coverage", &config);
  EXPECT_EQ(config.legacy_strategy(), msg::LEGACY_STRATEGY_NAMED);
  EXPECT_EQ(StrategyOf(*FromCdr<msg::SessionConfig>(ToCdr(config))), "coverage");
  SetStrategy("wander", &goal);
  EXPECT_EQ(goal.legacy_strategy(), msg::LEGACY_STRATEGY_WANDER);
  EXPECT_EQ(StrategyOf(goal), "wander");
}

}  // namespace
}  // namespace bionic::dds
