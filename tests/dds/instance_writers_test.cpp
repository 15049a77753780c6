// A writer per instance (DDS domain 172): each session's maps come from a writer of their own,
// so that no writer's history holds a quiet session's map far behind a busy one's (the holes
// whose GAPs every reader walks, instance_writers.h).
#include "dds/instance_writers.h"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>

#include "dds/service_pump.h"
#include "support/dds_test_options.h"

namespace bionic::dds {
namespace {

constexpr int kDomain = 172;

msg::MapEstimate Map(const std::string& session, uint64_t version) {
  msg::MapEstimate map;
  map.session_id(session);
  map.version(version);
  map.estimate().assign(100, static_cast<double>(version));
  map.variance().assign(100, 1.0);
  return map;
}

TEST(InstanceWriters, EachSessionsMapsComeFromAWriterOfItsOwnThatGoesWithIt) {
  auto node = Participant::Create(testing::TestDdsOptions(kDomain, "instances-node"));
  ASSERT_TRUE(node.ok()) << node.status().ToString();
  auto peer = Participant::Create(testing::TestDdsOptions(kDomain, "instances-peer"));
  ASSERT_TRUE(peer.ok()) << peer.status().ToString();
  auto reader = (*peer)->CreateReader<msg::MapEstimate>();
  ASSERT_TRUE(reader.ok());
  ServicePump pump(**node);
  auto* maps = pump.MakeInstanceWriters<msg::MapEstimate>(
      [](const msg::MapEstimate& m) { return m.session_id(); }, 2);
  ASSERT_NE(maps, nullptr);

  // Per session: the newest version the reader has, the writers it came from, and whether the
  // instance went away.
  std::map<std::string, uint64_t> newest;
  std::map<std::string, std::set<std::string>> writers;
  std::map<std::string, bool> gone;
  std::map<std::string, std::array<uint8_t, 16>> instance;
  const auto take = [&] {
    for (auto& s : (*reader)->Take()) {
      if (!s.meta.valid_data) {
        for (const auto& [session, handle] : instance) {
          if (handle == s.meta.instance) gone[session] = !s.meta.instance_alive;
        }
        continue;
      }
      newest[s.data.session_id()] = s.data.version();
      writers[s.data.session_id()].insert(s.meta.writer_guid);
      instance[s.data.session_id()] = s.meta.instance;
      EXPECT_TRUE(pump.FromOwnWriter(s.meta)) << "the pump's own map";
    }
  };
  // Turns of the pump (which flushes held maps) until `done`, or 20 s.
  const auto run_until = [&](const std::function<bool()>& done) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    EXPECT_TRUE(pump.Run([&] {
                      take();
                      return done() || std::chrono::steady_clock::now() > deadline;
                    })
                    .ok());
    return done();
  };

  ASSERT_TRUE(maps->Write(Map("quiet", 1)).ok());
  for (uint64_t v = 1; v <= 5; ++v) {
    ASSERT_TRUE(maps->Write(Map("busy", v)).ok());
    ASSERT_TRUE(run_until([&] { return newest["busy"] == v; })) << "busy v" << v;
  }
  ASSERT_TRUE(run_until([&] { return newest["quiet"] == 1; }));
  EXPECT_EQ(maps->size(), 2u);
  ASSERT_EQ(writers["busy"].size(), 1u);
  ASSERT_EQ(writers["quiet"].size(), 1u);
  EXPECT_NE(*writers["busy"].begin(), *writers["quiet"].begin());

  // At the bound, a third session is refused with why; once one has gone, it has room.
  const Status refused = maps->Write(Map("third", 1));
  EXPECT_EQ(refused.code(), Status::Code::kResourceExhausted) << refused.ToString();
  EXPECT_NE(refused.message().find("third"), std::string::npos) << refused.ToString();
  ASSERT_TRUE(maps->Unregister(Map("quiet", 0)).ok());
  EXPECT_EQ(maps->Unregister(Map("quiet", 0)).code(), Status::Code::kNotFound);
  EXPECT_EQ(maps->size(), 1u);
  EXPECT_TRUE(run_until([&] { return gone["quiet"]; })) << "readers see the instance go";
  // Its writer goes once the reader has acknowledged that.
  EXPECT_TRUE(run_until([&] { return maps->Write(Map("third", 1)).ok(); }));
  EXPECT_TRUE(run_until([&] { return newest["third"] == 1; }));
  EXPECT_FALSE(gone["busy"]);
}

}  // namespace
}  // namespace bionic::dds
