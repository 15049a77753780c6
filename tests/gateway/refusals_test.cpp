// One mapping from a Status to an HTTP status: the tagged refusals first, told apart by the
// tag's identity (a message or a context added on the way does not change them), then the
// codes.
#include <gtest/gtest.h>

#include "gateway/http_api.h"
#include "gateway/refusals.h"
#include "gateway/registry.h"

namespace bionic::gateway {
namespace {

TEST(Refusals, EachTaggedRefusalHasItsOwnStatusAndKeepsItThroughContext) {
  const std::pair<const StatusTag*, int> tagged[] = {
      {&kSessionEnded, 410},       {&kStateInTheWay, 409}, {&kBodyTooLarge, 413},
      {&kHeadTooLarge, 431},       {&kUrlTooLong, 414},    {&kLengthRequired, 411},
      {&kRangeNotSatisfiable, 416}};
  for (const auto& [tag, http] : tagged) {
    const Status s = Status::InvalidArgument("refused").WithTag(*tag);
    EXPECT_EQ(HttpStatusFor(s), http) << tag->name;
    EXPECT_EQ(HttpStatusFor(s.WithContext("reading r-1")), http) << tag->name;
    EXPECT_TRUE(s.WithContext("x").Is(*tag));
  }
  // The session layer's "ended" is a tag, not a message to compare.
  EXPECT_EQ(HttpStatusFor(SessionEnded()), 410);
  EXPECT_TRUE(IsSessionEnded(SessionEnded().WithContext("join")));
  EXPECT_FALSE(IsSessionEnded(Status::FailedPrecondition(kSessionEndedMessage)));
  EXPECT_EQ(HttpStatusFor(Status::FailedPrecondition(kSessionEndedMessage)), 422);
}

TEST(Refusals, ATagOfTheSameNameIsAnotherTagAndOkTakesNone) {
  static constexpr StatusTag kLookalike{"session ended"};
  const Status s = Status::FailedPrecondition("x").WithTag(kLookalike);
  EXPECT_FALSE(s.Is(kSessionEnded));
  EXPECT_EQ(HttpStatusFor(s), 422);
  EXPECT_EQ(Status::Ok().WithTag(kBodyTooLarge).tag(), nullptr);
  EXPECT_EQ(HttpStatusFor(Status::ResourceExhausted("busy")), 429);
  EXPECT_EQ(HttpStatusFor(Status::Unavailable("down")), 503);
  EXPECT_EQ(HttpStatusFor(Status::Internal("bug")), 500);
}

}  // namespace
}  // namespace bionic::gateway
