#include "sensor_core/notification_framer.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fake_phone_link.h"

namespace bionic::firmware {
namespace {

using testing::FakePhoneLink;

std::string LineOf(size_t length) {
  std::string line;
  for (size_t i = 0; i + 1 < length; ++i) line += static_cast<char>('a' + i % 26);
  return line + '\n';
}

TEST(NotificationPayloadBytes, IsMtuMinusThreeWithinTheSpecLimits) {
  EXPECT_EQ(NotificationPayloadBytes(23), 20u);
  EXPECT_EQ(NotificationPayloadBytes(185), 182u);
  EXPECT_EQ(NotificationPayloadBytes(247), 244u);
  EXPECT_EQ(NotificationPayloadBytes(517), 514u);
  EXPECT_EQ(NotificationPayloadBytes(0), 20u);      // never below the minimum MTU
  EXPECT_EQ(NotificationPayloadBytes(9000), 514u);  // never above the maximum
}

class FramingAcrossMtus : public ::testing::TestWithParam<uint16_t> {};

TEST_P(FramingAcrossMtus, ChunksReassembleToTheLinesAndNeverMixTwoLines) {
  const uint16_t mtu = GetParam();
  const size_t payload = NotificationPayloadBytes(mtu);
  FakePhoneLink link;
  link.att_mtu = mtu;
  NotificationFramer framer(16);
  // Lengths around the chunk boundaries, and the longest response line.
  const std::vector<size_t> lengths = {1,           2,           payload - 1,     payload,
                                       payload + 1, 2 * payload, 2 * payload + 1, 512};
  std::string expected;
  size_t expected_notifications = 0;
  for (size_t length : lengths) {
    const std::string line = LineOf(length);
    ASSERT_TRUE(framer.Enqueue(line));
    expected += line;
    expected_notifications += (length + payload - 1) / payload;
  }
  framer.Pump(link);
  EXPECT_TRUE(framer.empty());

  std::string reassembled;
  for (const std::string& n : link.notifications) {
    EXPECT_LE(n.size(), payload);
    EXPECT_FALSE(n.empty());
    // An LF is only ever the last byte of a notification.
    const size_t lf = n.find('\n');
    EXPECT_TRUE(lf == std::string::npos || lf == n.size() - 1) << n;
    reassembled += n;
  }
  EXPECT_EQ(reassembled, expected);
  EXPECT_EQ(link.notifications.size(), expected_notifications);
}

INSTANTIATE_TEST_SUITE_P(Mtus, FramingAcrossMtus,
                         ::testing::Values<uint16_t>(23, 24, 27, 104, 185, 247, 512, 517));

TEST(NotificationFramer, FollowsAnMtuChangeBetweenChunks) {
  FakePhoneLink link;
  link.att_mtu = 23;
  link.refuse_every_other = true;  // stops Pump after each accepted chunk
  NotificationFramer framer(4);
  ASSERT_TRUE(framer.Enqueue(LineOf(300)));
  framer.Pump(link);  // refused
  framer.Pump(link);  // one 20-byte chunk
  ASSERT_EQ(link.notifications.size(), 1u);
  EXPECT_EQ(link.notifications[0].size(), 20u);
  link.att_mtu = 247;
  link.refuse_every_other = false;
  framer.Pump(link);
  ASSERT_EQ(link.notifications.size(), 3u);
  EXPECT_EQ(link.notifications[1].size(), 244u);
  EXPECT_EQ(link.notifications[2].size(), 300u - 20u - 244u);
}

TEST(NotificationFramer, RetriesARefusedChunkWithTheSameBytes) {
  FakePhoneLink link;
  link.att_mtu = 23;
  link.refuse_every_other = true;
  NotificationFramer framer(4);
  const std::string line = LineOf(95);
  ASSERT_TRUE(framer.Enqueue(line));
  for (int i = 0; i < 20 && !framer.empty(); ++i) framer.Pump(link);
  EXPECT_TRUE(framer.empty());
  std::string reassembled;
  for (const std::string& n : link.notifications) reassembled += n;
  EXPECT_EQ(reassembled, line);
  EXPECT_EQ(link.notifications.size(), 5u);
}

TEST(NotificationFramer, DropsLinesBeyondItsCapacity) {
  NotificationFramer framer(2);
  EXPECT_TRUE(framer.Enqueue("a\n"));
  EXPECT_TRUE(framer.Enqueue("b\n"));
  EXPECT_FALSE(framer.Enqueue("c\n"));
  EXPECT_EQ(framer.queued_lines(), 2u);
  framer.Clear();
  EXPECT_TRUE(framer.empty());
}

}  // namespace
}  // namespace bionic::firmware
