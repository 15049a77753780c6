// Sessions are admitted against what the kriging service can hold: every kept session at its
// bound leaves room for the new one, or it is refused with the figures; an ended session holds
// only what it has; and what the kriging service reports holding is checked too.
#include <gtest/gtest.h>

#include "gateway/event_hub.h"
#include "gateway/gateway_store.h"
#include "gateway/registry.h"
#include "session/kriging_capacity.h"
#include "support/session_requests.h"
#include "support/temp_dir.h"

namespace bionic::gateway {
namespace {

namespace api = ::bionic::api::v1;

constexpr int64_t kNow = 1'765'760'000'000;  // Unix ms

api::CreateSessionRequest Grid(uint32_t width, uint32_t height) {
  return testing::GridRequest(width, height, 4.0);
}

size_t NeedOf(uint32_t width, uint32_t height, const RegistryOptions& options) {
  GridSpec grid;
  grid.width = static_cast<int>(width);
  grid.height = static_cast<int>(height);
  return session::SessionKrigingBytesAtMost(
      grid, static_cast<size_t>(options.max_readings_per_session), options.kriging_budget.local);
}

const api::Limit* LimitNamed(const api::Health& health, const std::string& name) {
  for (const api::Limit& l : health.limits()) {
    if (l.name() == name) return &l;
  }
  return nullptr;
}

class KrigingAdmission : public ::testing::Test {
 protected:
  void SetUp() override {
    options_.join_key = "0123456789abcdef0123456789abcdef";
    options_.laptop_key = "laptop";
    // Room for three 100 × 100 sessions at their bound and a 10 × 10 one, not four; an ended
    // session without readings still holds its maps (a few MiB).
    Start(session::MibOf(3 * NeedOf(100, 100, options_) + NeedOf(10, 10, options_)) + 8);
  }

  void Start(size_t budget_mib) {
    registry_.reset();
    const auto dir = testing::TestTempDir("bionic_kriging_admission");
    auto opened = GatewayStore::Open((dir / "gateway.sqlite").string());
    ASSERT_TRUE(opened.ok());
    store_ = std::make_unique<GatewayStore>(std::move(opened).value());
    options_.kriging_budget.memory_mib = budget_mib;
    Outbox recovered;
    auto made = Registry::Create(store_.get(), &hub_, options_, &recovered);
    ASSERT_TRUE(made.ok()) << made.status().ToString();
    registry_ = std::move(made).value();
  }

  RegistryOptions options_;
  EventHub hub_{1};
  std::unique_ptr<GatewayStore> store_;
  std::unique_ptr<Registry> registry_;
};

TEST_F(KrigingAdmission, ASessionIsRefusedWithItsFiguresOnceTheBudgetIsCommitted) {
  Outbox out;
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i) {
    auto made = registry_->CreateSession(Grid(100, 100), kNow, &out);
    ASSERT_TRUE(made.ok()) << made.status().ToString();
    EXPECT_EQ(made->session().readings_max(),
              static_cast<uint32_t>(options_.max_readings_per_session));
    ids.push_back(made->session().session_id());
  }
  const auto fourth = registry_->CreateSession(Grid(100, 100), kNow, &out);
  ASSERT_EQ(fourth.status().code(), Status::Code::kResourceExhausted);
  const std::string& why = fourth.status().message();
  EXPECT_NE(why.find("kriging service's memory is committed"), std::string::npos) << why;
  EXPECT_NE(why.find("10000 cells needs up to " +
                     std::to_string(session::MibOf(NeedOf(100, 100, options_))) + " MiB"),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("smaller grid"), std::string::npos) << why;
  // A small grid still fits in what is left.
  EXPECT_TRUE(registry_->CreateSession(Grid(10, 10), kNow, &out).ok());

  const api::Health health = registry_->Health(kNow);
  const api::Limit* memory = LimitNamed(health, "krigingMemoryMb");
  ASSERT_NE(memory, nullptr);
  EXPECT_EQ(memory->max(), options_.kriging_budget.memory_mib);
  EXPECT_GE(memory->used(), session::MibOf(3 * NeedOf(100, 100, options_)));
  EXPECT_LE(memory->used(), memory->max());

  // An ended session no longer grows: it holds what its readings hold, and makes room.
  ASSERT_TRUE(registry_->EndSession(ids[0], kNow + 1000, &out).ok());
  EXPECT_TRUE(registry_->CreateSession(Grid(100, 100), kNow + 2000, &out).ok());
  EXPECT_LT(LimitNamed(registry_->Health(kNow + 2000), "krigingMemoryMb")->used(),
            memory->used() + session::MibOf(NeedOf(100, 100, options_)));
}

TEST_F(KrigingAdmission, AGridBeyondTheWholeBudgetIsABadRequest) {
  Start(256);
  ASSERT_GT(NeedOf(500, 500, options_), options_.kriging_budget.memory_bytes());
  Outbox out;
  const auto huge = registry_->CreateSession(Grid(500, 500), kNow, &out);
  ASSERT_EQ(huge.status().code(), Status::Code::kInvalidArgument);
  EXPECT_NE(huge.status().message().find("more than its whole budget of 256 MiB"),
            std::string::npos)
      << huge.status().message();
  EXPECT_TRUE(registry_->CreateSession(Grid(50, 50), kNow, &out).ok());
}

TEST_F(KrigingAdmission, AKrigingServiceHoldingMoreThanTheBudgetIsAProblem) {
  msg::ServiceStatus status;
  status.kind("kriging");
  status.service_id("kriging-0");
  msg::SessionLoad load;
  load.session_id("s-from-elsewhere");
  load.memory_bytes(options_.kriging_budget.memory_bytes() + 1);
  status.loads().push_back(load);
  registry_->OnServiceSeen(status, kNow);
  EXPECT_NE(registry_->Health(kNow).DebugString().find("kriging-0 holds"), std::string::npos);
  status.loads().front().memory_bytes(1 << 20);
  registry_->OnServiceSeen(status, kNow);
  EXPECT_EQ(registry_->Health(kNow).DebugString().find("kriging-0 holds"), std::string::npos);
}

}  // namespace
}  // namespace bionic::gateway
