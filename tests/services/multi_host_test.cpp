// Three "hosts" as network namespaces joined by a bridge, DDS between them over UDP only and
// discovered only through a Fast DDS Discovery Server: A runs the Discovery Server, the
// gateway, the recorder, the simulated agents and this test's observer; B runs a kriging
// instance; C runs another kriging instance and the planner. The test cuts B's link, expects
// B's session to get maps from C within 10 s with no reading lost, restores the link and
// expects the session back on B with one publisher per session. A packet capture on the bridge
// checks that nothing crossed it by multicast and that discovery went only to and from the
// server.
//
// Needs root (ip netns); skips, saying why, elsewhere. BIONIC_MULTIHOST_TAKEOVER_AFTER_MS
// overrides the instances' --takeover-after-ms (0 disables takeover, and the test fails).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <tuple>

#include "core/clock.h"
#include "core/subprocess.h"
#include "dds/participant.h"
#include "dds/wakeup.h"
#include "kriging/ownership.h"
#include "services/bridge_capture.h"
#include "services/test_session.h"
#include "store/session_store.h"
#include "support/file_contents.h"

namespace bionic {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using dds::Millis;

constexpr const char* kServerIp = "198.18.0.1";  // host A
constexpr int kServerPort = 11811;
constexpr const char* kHostIp[] = {"198.18.0.1", "198.18.0.2", "198.18.0.3"};
constexpr const char* kHostName[] = {"a", "b", "c"};

std::string FindExecutable(std::initializer_list<const char*> candidates) {
  for (const char* path : candidates) {
    if (access(path, X_OK) == 0) return path;
  }
  return "";
}

// Runs a command to completion; its output goes to `log`.
int RunToEnd(const std::vector<std::string>& argv, const std::string& log) {
  Subprocess p(argv, {}, log);
  return p.started() ? p.Wait(std::chrono::seconds(20)) : -1;
}

// Namespaces s (the switch: a bridge), a, b, c; each host has eth0 on the bridge. Named after
// this process so that parallel runs do not collide; removed in the destructor.
class Hosts {
 public:
  explicit Hosts(std::string ip) : ip_(std::move(ip)) {
    prefix_ = "bmh" + std::to_string(getpid());
    log_ = (fs::path(::testing::TempDir()) / (prefix_ + "-ip.log")).string();
  }
  ~Hosts() { Destroy(); }

  std::string ns(const std::string& host) const { return prefix_ + host; }
  std::string port(int host) const { return std::string("v") + kHostName[host]; }

  // Empty on success, else what failed (with ip's message).
  std::string Create() {
    for (const char* h : {"s", "a", "b", "c"}) {
      if (Ip({"netns", "add", ns(h)}) != 0) return Failure("ip netns add " + ns(h));
      created_.push_back(ns(h));
    }
    const std::string s = ns("s");
    if (Ip({"-n", s, "link", "add", "br0", "type", "bridge"}) != 0 ||
        Ip({"-n", s, "link", "set", "br0", "up"}) != 0) {
      return Failure("bridge");
    }
    for (int h = 0; h < 3; ++h) {
      const std::string host = ns(kHostName[h]);
      if (Ip({"-n", s, "link", "add", port(h), "type", "veth", "peer", "name", "eth0", "netns",
              host}) != 0 ||
          Ip({"-n", s, "link", "set", port(h), "master", "br0"}) != 0 ||
          Ip({"-n", s, "link", "set", port(h), "up"}) != 0 ||
          Ip({"-n", host, "addr", "add", std::string(kHostIp[h]) + "/24", "dev", "eth0"}) != 0 ||
          Ip({"-n", host, "link", "set", "eth0", "up"}) != 0 ||
          Ip({"-n", host, "link", "set", "lo", "up"}) != 0) {
        return Failure("link of host " + std::string(kHostName[h]));
      }
    }
    return "";
  }
  bool SetLink(int host, bool up) {
    return Ip({"-n", ns("s"), "link", "set", port(host), up ? "up" : "down"}) == 0;
  }
  void Destroy() {
    for (const std::string& name : created_) Ip({"netns", "del", name});
    created_.clear();
  }
  // argv prefix that runs a program on a host.
  std::vector<std::string> On(int host) const {
    return {ip_, "netns", "exec", ns(kHostName[host])};
  }

 private:
  int Ip(std::vector<std::string> args) {
    args.insert(args.begin(), ip_);
    return RunToEnd(args, log_);
  }
  std::string Failure(const std::string& what) { return what + " failed: " + testing::Slurp(log_); }

  std::string ip_, prefix_, log_;
  std::vector<std::string> created_;
};

// The calling thread enters a named network namespace (threads and sockets it creates later
// are in it too). Returns false if it could not.
struct MapSeen {
  std::string session, producer;
  uint64_t version;
  uint32_t count;
  int64_t computed_ms;
  Clock::time_point at;
};

TEST(MultiHost, ALostHostsSessionsAreTakenOverAndHandedBackWithNothingLost) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to create network namespaces (ip netns)";
  const std::string ip = FindExecutable({"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"});
  if (ip.empty()) GTEST_SKIP() << "no ip command (iproute2)";
  const std::string server =
      FindExecutable({"/usr/bin/fast-discovery-server", "/usr/sbin/fast-discovery-server"});
  if (server.empty()) GTEST_SKIP() << "no fast-discovery-server (Debian package fastdds-tools)";
  Hosts hosts(ip);
  const std::string why = hosts.Create();
  if (!why.empty()) GTEST_SKIP() << "cannot build network namespaces here: " << why;

  const fs::path dir = fs::path(::testing::TempDir()) / "bionic_multi_host";
  fs::remove_all(dir);
  fs::create_directories(dir);

  testing::Capture capture;
  capture.server_ip = kServerIp;
  capture.server_port = kServerPort;
  // Fast DDS's well-known prefix of server 0: "DS" 0x00 "_EPROSIMA" … (the -i 0 server).
  const uint8_t prefix[12] = {0x44, 0x53, 0x00, 0x5f, 0x45, 0x50,
                              0x52, 0x4f, 0x53, 0x49, 0x4d, 0x41};
  std::memcpy(capture.server_prefix.data(), prefix, 12);
  std::thread capturer(testing::RunCapture, &capture, hosts.ns("s"));
  struct Joiner {
    testing::Capture& c;
    std::thread& t;
    ~Joiner() {
      c.stop = true;
      if (t.joinable()) t.join();
    }
  } joiner{capture, capturer};
  while (!capture.ready) std::this_thread::sleep_for(Millis(10));
  ASSERT_FALSE(capture.failed) << "could not capture on the bridge";

  const std::string discovery = std::string(kServerIp) + ":" + std::to_string(kServerPort);
  const std::string profile = std::string(BIONIC_SOURCE_DIR) + "/deploy/dds/udp-only.xml";
  const std::vector<std::string> env = {
      "BIONIC_DOMAIN_ID=140", "BIONIC_DDS_LOCALHOST=0", "BIONIC_DDS_PROFILES=" + profile,
      "ROS_DISCOVERY_SERVER=" + discovery, "BIONIC_LOG_LEVEL=info"};
  std::map<std::string, std::unique_ptr<Subprocess>> processes;
  // Stops every process, including on a failed assertion; the namespaces go with `hosts`.
  struct Stopper {
    std::map<std::string, std::unique_ptr<Subprocess>>& p;
    ~Stopper() {
      for (auto& [name, process] : p) {
        if (process && process->running()) process->Stop(name == "discovery" ? SIGINT : SIGTERM);
      }
    }
  } stopper{processes};
  auto start = [&](const std::string& name, int host, std::vector<std::string> args) {
    std::vector<std::string> argv = hosts.On(host);
    argv.insert(argv.end(), args.begin(), args.end());
    auto& slot = processes[name];
    slot = std::make_unique<Subprocess>(argv, env, (dir / (name + ".log")).string());
    ASSERT_TRUE(slot->started()) << name;
  };
  const char* takeover_env = std::getenv("BIONIC_MULTIHOST_TAKEOVER_AFTER_MS");
  const std::string takeover = takeover_env ? takeover_env : "5000";

  // Sessions that the rule gives one to each kriging instance.
  std::string on_b, on_c;
  for (int i = 0; on_b.empty() || on_c.empty(); ++i) {
    const std::string id = "field-" + std::to_string(i);
    const bool b = kriging::SessionOwnership::Score("kriging-b", id) >
                   kriging::SessionOwnership::Score("kriging-c", id);
    (b ? on_b : on_c) = id;
  }

  start("discovery", 0, {server, "-i", "0", "-l", kServerIp, "-p", std::to_string(kServerPort)});
  // The observer is a participant on host A like the others.
  ASSERT_TRUE(testing::EnterNamespace(hosts.ns("a")));
  setenv("ROS_DISCOVERY_SERVER", discovery.c_str(), 1);
  dds::DdsOptions options;
  options.domain_id = 140;
  options.localhost_only = false;
  options.profiles_file = profile;
  options.participant_name = "observer";
  auto participant = dds::Participant::Create(options);
  ASSERT_TRUE(participant.ok()) << participant.status().ToString();
  auto configs = std::move((*participant)->CreateWriter<msg::SessionConfig>()).value();
  auto maps = std::move((*participant)->CreateReader<msg::MapEstimate>()).value();
  auto readings = std::move((*participant)->CreateReader<msg::Measurement>()).value();
  auto statuses = std::move((*participant)->CreateReader<msg::ServiceStatus>()).value();
  auto goals = std::move((*participant)->CreateReader<msg::GoalAssignment>()).value();
  dds::Wakeup wakeup;
  maps->SetDataCallback(wakeup.Callback());
  statuses->SetDataCallback(wakeup.Callback());

  start("recorder", 0, {BIONIC_EXE, "recorder", "--store", (dir / "store.sqlite").string()});
  start("gateway", 0,
        {BIONIC_EXE, "gateway", "--no-https", "--http-port", "18640", "--data-dir",
         (dir / "gateway").string()});
  start("kriging-b", 1,
        {BIONIC_EXE, "kriging", "--id", "kriging-b", "--takeover-after-ms", takeover});
  start("kriging-c", 2,
        {BIONIC_EXE, "kriging", "--id", "kriging-c", "--takeover-after-ms", takeover});
  start("planner", 2, {BIONIC_EXE, "planner", "--agent-timeout", "60"});
  ASSERT_TRUE(configs->Write(session::ConfigFromSpec(testing::TestSpec(on_b))).ok());
  ASSERT_TRUE(configs->Write(session::ConfigFromSpec(testing::TestSpec(on_c))).ok());
  for (const auto& [name, session] : {std::pair{"agents-b", on_b}, std::pair{"agents-c", on_c}}) {
    start(name, 0,
          {BIONIC_EXE, "simagent", "--session", session, "--agents", "2", "--prefix", name,
           "--seed", "7", "--time-scale", "25", "--gps-noise", "0.3"});
  }

  // What the observer on A sees.
  std::vector<MapSeen> seen;
  std::map<std::string, std::set<std::string>> reading_ids;
  std::map<std::string, msg::ServiceStatus> heartbeat;  // newest per kind-instance
  std::map<std::string, Clock::time_point> heartbeat_at;
  std::map<std::string, uint64_t> newest_goal_map_version;  // per session
  auto pump = [&] {
    for (auto& s : maps->Take()) {
      if (s.meta.valid_data) {
        seen.push_back({s.data.session_id(), s.data.producer(), s.data.version(),
                        s.data.measurement_count(), s.data.computed_unix_ms(), Clock::now()});
      }
    }
    for (auto& s : readings->Take()) {
      if (s.meta.valid_data) reading_ids[s.data.session_id()].insert(s.data.measurement_id());
    }
    for (auto& s : statuses->Take()) {
      if (!s.meta.valid_data) continue;
      const std::string who = kriging::SessionOwnership::InstanceOf(s.data.service_id());
      heartbeat[who] = s.data;
      heartbeat_at[who] = Clock::now();
    }
    for (auto& s : goals->Take()) {
      if (!s.meta.valid_data) continue;
      uint64_t& v = newest_goal_map_version[s.data.session_id()];
      v = std::max(v, s.data.map_version());
    }
  };
  auto wait_until = [&](const auto& done, std::chrono::seconds timeout) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      pump();
      if (done()) return true;
      if (Clock::now() > deadline) return false;
      wakeup.Wait(Millis(100));
    }
  };
  // Maps computed after `after_ms` (every host shares this machine's clock): not the copies
  // a writer sends again to readers it matches anew after a reconnection.
  auto maps_from = [&](const std::string& session, const std::string& producer, int64_t after_ms) {
    int n = 0;
    for (const MapSeen& m : seen)
      n += m.session == session && m.producer == producer && m.computed_ms >= after_ms;
    return n;
  };
  // Latest heartbeats of both instances, both newer than `after`, each claiming only its own.
  auto one_owner_each = [&](Clock::time_point after) {
    for (const char* who : {"kriging-b", "kriging-c"}) {
      if (!heartbeat.count(who) || heartbeat_at[who] <= after) return false;
    }
    std::map<std::string, std::set<std::string>> owners;
    for (const char* who : {"kriging-b", "kriging-c"}) {
      for (const msg::SessionClaim& c : heartbeat[who].claims()) {
        if (c.owned()) owners[c.session_id()].insert(who);
      }
    }
    return owners[on_b] == std::set<std::string>{"kriging-b"} &&
           owners[on_c] == std::set<std::string>{"kriging-c"};
  };
  const int64_t begin_ms = NowUnixMs();

  ASSERT_TRUE(wait_until(
      [&] {
        return maps_from(on_b, "kriging-b", begin_ms) >= 3 &&
               maps_from(on_c, "kriging-c", begin_ms) >= 3 && one_owner_each(Clock::time_point{});
      },
      std::chrono::seconds(30)))
      << "no maps from both hosts; see " << dir;

  // Host B is lost.
  const auto cut = Clock::now();
  const int64_t cut_ms = NowUnixMs();
  ASSERT_TRUE(hosts.SetLink(1, false));
  const bool taken = wait_until([&] { return maps_from(on_b, "kriging-c", cut_ms) > 0; },
                                std::chrono::seconds(15));
  ASSERT_TRUE(taken) << "session " << on_b << " got no map from kriging-c after B's link was cut";
  Clock::time_point first_takeover_map;
  uint64_t first_takeover_version = 0;
  for (const MapSeen& m : seen) {
    if (m.session == on_b && m.producer == "kriging-c" && m.at > cut) {
      first_takeover_map = m.at;
      first_takeover_version = m.version;
      break;
    }
  }
  const double takeover_s = std::chrono::duration<double>(first_takeover_map - cut).count();
  EXPECT_LE(takeover_s, 10.0);
  // Stay cut long enough for every participant lease (10 s) to expire: the host is gone for
  // DDS too, not only for the heartbeats. Meanwhile B's agents keep being answered.
  ASSERT_TRUE(wait_until(
      [&] {
        return Clock::now() - cut > std::chrono::seconds(12) &&
               maps_from(on_b, "kriging-c", cut_ms) >= 3 &&
               newest_goal_map_version[on_b] >= first_takeover_version;
      },
      std::chrono::seconds(25)))
      << "kriging-c's maps of " << on_b << " did not reach the planner's goals";

  // Host B is back: the session returns to it, and each session settles with one owner.
  const auto restored = Clock::now();
  const int64_t restored_ms = NowUnixMs();
  ASSERT_TRUE(hosts.SetLink(1, true));
  ASSERT_TRUE(wait_until(
      [&] { return maps_from(on_b, "kriging-b", restored_ms) >= 2 && one_owner_each(restored); },
      std::chrono::seconds(30)))
      << "session " << on_b << " did not settle back on kriging-b";

  // Stop the agents; every reading they published must be stored and in the last maps.
  for (const char* name : {"agents-b", "agents-c"}) EXPECT_EQ(processes[name]->Stop(SIGTERM), 0);
  std::map<std::string, msg::ServiceStatus> last;
  auto recorder_count = [&] {
    if (!heartbeat.count("recorder")) return uint64_t{0};
    for (const auto& c : heartbeat["recorder"].counters())
      if (c.name() == "readings_stored") return c.value();
    return uint64_t{0};
  };
  auto newest_count = [&](const std::string& session) {
    uint64_t version = 0;
    uint32_t count = 0;
    for (const MapSeen& m : seen) {
      if (m.session == session && m.version > version) {
        version = m.version;
        count = m.count;
      }
    }
    return count;
  };
  const bool complete = wait_until(
      [&] {
        return recorder_count() == reading_ids[on_b].size() + reading_ids[on_c].size() &&
               newest_count(on_b) == reading_ids[on_b].size() &&
               newest_count(on_c) == reading_ids[on_c].size();
      },
      std::chrono::seconds(15));
  EXPECT_TRUE(complete) << "recorder stored " << recorder_count() << " of "
                        << reading_ids[on_b].size() + reading_ids[on_c].size()
                        << "; newest maps count " << newest_count(on_b) << " and "
                        << newest_count(on_c);
  // The gateway on A hears kriging, the planner and the recorder across the hosts.
  const std::string curl = FindExecutable({"/usr/bin/curl"});
  if (!curl.empty()) {
    std::vector<std::string> argv = hosts.On(0);
    argv.insert(argv.end(), {curl, "-sS", "http://127.0.0.1:18640/healthz"});
    const std::string out = (dir / "healthz.json").string();
    EXPECT_EQ(RunToEnd(argv, out), 0);
    const std::string body = testing::Slurp(out);
    EXPECT_NE(body.find("\"status\":\"ok\""), std::string::npos) << body.substr(0, 300);
  }
  EXPECT_EQ(processes["recorder"]->Stop(SIGTERM), 0);
  auto store = store::SessionStore::Open((dir / "store.sqlite").string(), true);
  ASSERT_TRUE(store.ok());
  size_t lost = 0;
  for (const std::string& session : {on_b, on_c}) {
    auto rows = store->Readings(session);
    ASSERT_TRUE(rows.ok());
    std::set<std::string> stored;
    for (const auto& r : *rows) stored.insert(r.reading.measurement_id());
    for (const std::string& id : reading_ids[session]) lost += stored.count(id) == 0;
  }
  EXPECT_EQ(lost, 0u);

  // Two publishers for one session, by when each map was computed (all hosts share this
  // machine's clock): maps of the old owner computed after the new owner's first one.
  auto first_computed = [&](const std::string& producer, int64_t after_ms) {
    int64_t first = INT64_MAX;
    for (const MapSeen& m : seen) {
      if (m.session == on_b && m.producer == producer && m.computed_ms >= after_ms)
        first = std::min(first, m.computed_ms);
    }
    return first;
  };
  const int64_t c_first = first_computed("kriging-c", cut_ms);
  const int64_t b_back = first_computed("kriging-b", restored_ms);
  std::set<std::pair<std::string, uint64_t>> overlapping;  // (producer, version)
  for (const MapSeen& m : seen) {
    if (m.session != on_b) continue;
    const bool b_while_c =
        m.producer == "kriging-b" && m.computed_ms >= c_first && m.computed_ms < restored_ms;
    const bool c_after_b = m.producer == "kriging-c" && m.computed_ms >= b_back;
    if (b_while_c || c_after_b) overlapping.insert({m.producer, m.version});
  }
  // The same version from two instances: a map the cut-off side computed before the new owner
  // began, which only arrives at the reconnection; every reader keeps the copy it got first.
  // By version (first arrival standing), the producer must switch exactly twice for the lost
  // host's session and never for the other.
  size_t duplicate_versions = 0, stale_duplicates = 0;
  std::map<std::string, int> switches;
  for (const std::string& session : {on_b, on_c}) {
    std::map<uint64_t, std::vector<const MapSeen*>> by_version;  // in arrival order
    for (const MapSeen& m : seen) {
      if (m.session != session) continue;
      auto& list = by_version[m.version];
      bool again = false;
      for (const MapSeen* other : list) again |= other->producer == m.producer;
      if (!again) list.push_back(&m);  // the recorder's mirror repeats the same map
    }
    std::string previous;
    for (const auto& [version, list] : by_version) {
      if (list.size() > 1) {
        ++duplicate_versions;
        bool stale = true;
        for (size_t i = 1; i < list.size(); ++i) stale &= list[i]->computed_ms < c_first;
        stale_duplicates += stale;
      }
      const std::string& producer = list.front()->producer;
      if (!previous.empty() && producer != previous) ++switches[session];
      previous = producer;
    }
  }
  EXPECT_EQ(overlapping.size(), 0u);
  EXPECT_EQ(duplicate_versions, stale_duplicates) << "the same version computed by two owners";
  EXPECT_EQ(switches[on_b], 2);
  EXPECT_EQ(switches[on_c], 0);
  const size_t late_old_owner = overlapping.size();

  capture.stop = true;
  capturer.join();
  {
    std::lock_guard<std::mutex> lock(capture.mutex);
    std::string pairs, offending;
    for (const std::string& p : capture.unicast_pairs) pairs += "\n  " + p;
    for (const std::string& p : capture.discovery_between_clients) offending += "\n  " + p;
    EXPECT_GT(capture.user_data, 0u);
    EXPECT_GT(capture.discovery_via_server, 0u);
    EXPECT_EQ(capture.multicast_or_broadcast, 0u);
    EXPECT_TRUE(capture.discovery_between_clients.empty())
        << "discovery between clients, not through the server:" << offending;
    // The figures for the record (docs/deploy.md, the note).
    std::cout << "[ figures ] takeover " << takeover_s << " s from the cut to kriging-c's first map"
              << " (version " << first_takeover_version << "); readings "
              << reading_ids[on_b].size() + reading_ids[on_c].size() << ", lost " << lost
              << "; duplicate versions " << duplicate_versions << " (computed before the takeover "
              << stale_duplicates << "); producer switches " << switches[on_b] << " and "
              << switches[on_c] << "; maps computed by the old owner after the new owner's first "
              << late_old_owner << "\n"
              << "[ capture ] UDP " << capture.udp << ", RTPS " << capture.rtps
              << ", multicast/broadcast " << capture.multicast_or_broadcast << ", discovery "
              << capture.discovery
              << " (all to or from the server: " << capture.discovery_via_server
              << "), user data and liveliness " << capture.user_data << "; unicast pairs:" << pairs
              << "\n";
  }
}

}  // namespace
}  // namespace bionic
