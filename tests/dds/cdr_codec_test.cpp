// Stored samples decode after their type gained trailing fields (dds/cdr_codec.h).
#include "dds/cdr_codec.h"

#include <gtest/gtest.h>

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
  // The type before `start` and `start_team_size`: the same bytes without the empty string
  // (4 bytes of length, 1 of terminator, 3 of padding) and the number after it.
  const std::vector<uint8_t> before(now.begin(), now.end() - 12);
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
  // A goal stored before `start_spot`.
  msg::GoalAssignment goal;
  goal.session_id("s-1");
  goal.agent_id("a");
  goal.seq(7);
  goal.finished(true);
  const std::vector<uint8_t> goal_now = ToCdr(goal);
  const std::vector<uint8_t> goal_before(goal_now.begin(), goal_now.end() - 1);
  StatusOr<msg::GoalAssignment> old_goal = FromCdr<msg::GoalAssignment>(goal_before);
  ASSERT_TRUE(old_goal.ok()) << old_goal.status().ToString();
  EXPECT_EQ(old_goal->seq(), 7u);
  EXPECT_TRUE(old_goal->finished());
  EXPECT_FALSE(old_goal->start_spot());
  // Whole messages decode as they are; nothing decodes from nothing or from a cut-off header.
  EXPECT_EQ(FromCdr<msg::SessionConfig>(now)->session_id(), "s-1");
  EXPECT_FALSE(FromCdr<msg::SessionConfig>({}).ok());
}

}  // namespace
}  // namespace bionic::dds
