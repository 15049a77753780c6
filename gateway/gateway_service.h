// The gateway process without its loop: its options, and everything it sets up and does between
// DDS samples — the store, the certificate and secrets, both listeners and their routes, the
// Registry, republishing the journal after a restart, the heartbeat and expiring silent phones.
// gateway_node.cpp wires it to DDS on a dds::ServicePump.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include <bionic/msg/ServiceStatus.h>

#include "core/mutex.h"
#include "dds/participant.h"
#include "gateway/certificate.h"
#include "gateway/connection_guard.h"
#include "gateway/event_hub.h"
#include "gateway/gateway_store.h"
#include "gateway/http_api.h"
#include "gateway/registry.h"
#include "session/session_spec.h"

namespace bionic::gateway {

struct GatewayOptions {
  int https_port = 8443;                 // 0: choose a free port
  int http_port = 8080;                  // loopback only; 0: choose
  std::string bind_address = "0.0.0.0";  // HTTPS
  bool https = true;
  std::string data_dir;     // certificate, tokens, journal; default: data dir/gateway
  std::string webapp_dir;   // the pages; default: the source tree's webapp/
  std::string admin_token;  // default: a new random one, printed at start
  // What the loopback listener asks for (RegistryOptions::laptop_key); default: the one in
  // data_dir/laptop.key, made there if missing (`bionic up` removes it to make a new one).
  std::string laptop_key;
  std::string public_host;  // in join URLs; default: the first LAN IPv4 address
  // Connections served at once per listener, each on its own thread (an open event stream
  // holds one); the loopback listener gets a quarter (all of them with https = false).
  int worker_threads = 1024;
  // From one address other than 127.0.0.1, per listener.
  int max_connections_per_ip = 64;
  // A request's head (idle keep-alive time included) must arrive within this, and its body
  // and answer within this again; event streams are exempt once open.
  int request_timeout_ms = 10000;
  // A phone silent this long leaves the partition (the planner's own timeout, by default).
  int agent_silence_s = static_cast<int>(session::kAgentSilenceTimeoutMs / 1000);
  double rate_per_s = 10.0;  // requests per agent per second (burst rate_burst)
  double rate_burst = 20.0;
  // The kriging service's memory budget that sessions are admitted against, MiB
  // (RegistryOptions::kriging_budget).
  size_t kriging_memory_mib = session::KrigingBudget{}.memory_mib;
  // Called once both listeners are bound (with the ports chosen when 0 was asked for).
  std::function<void(int http_port, int https_port)> on_listening;

  bool IsValid(std::string* error) const;
};

// Where the gateway's Outboxes go on DDS.
struct GatewayWriters {
  dds::Writer<msg::SessionConfig>* configs = nullptr;
  dds::Writer<msg::AgentState>* states = nullptr;  // its liveliness is the phones' presence
  dds::Writer<msg::Measurement>* readings = nullptr;
};

// Puts each Outbox on the writers, one Outbox at a time (handlers publish from many threads).
class DdsPublisher : public Publisher {
 public:
  explicit DdsPublisher(const GatewayWriters& writers) : writers_(writers) {}
  Status Publish(const Outbox& out) override;

 private:
  Mutex mutex_;
  GatewayWriters writers_ GUARDED_BY(mutex_);
};

class GatewayService {
 public:
  // Checks `options`, opens the store in the data folder, loads or makes the certificate and
  // the secrets, binds both listeners, loads the Registry and publishes its sessions (the
  // journal's readings follow, a page per Turn), and starts serving. Says where it listens on
  // `out` and in data_dir/listening.json, then calls options.on_listening.
  static StatusOr<std::unique_ptr<GatewayService>> Start(const GatewayOptions& options,
                                                         const GatewayWriters& writers,
                                                         std::ostream& out);
  ~GatewayService();  // Stop()

  Registry& registry() { return *registry_; }

  // From DDS. `from_recorder`: the reading came from another writer than the gateway's own,
  // which for a phone's reading is the recorder's mirror of it.
  void OnMap(const msg::MapEstimate& map) { registry_->OnMap(map); }
  void OnGoal(const msg::GoalAssignment& goal) { registry_->OnGoal(goal); }
  void OnReading(const msg::Measurement& m, bool from_recorder) {
    registry_->OnReading(m, from_recorder);
  }
  void OnServiceSeen(const msg::ServiceStatus& status, int64_t now_ms) {
    registry_->OnServiceSeen(status, now_ms);
  }
  // After a turn's samples: the recorder's confirmations, the held-back "agents" events, a page
  // of the journal's republishing, and the phones' presence.
  void Turn(int64_t now_ms);
  // What `bionic status` shows of the gateway: each bound's use and maximum, and its problems.
  msg::ServiceStatus Heartbeat(int64_t now_ms) const;
  // Phones silent for agent_silence_s leave (published at once), and ended sessions past
  // their residency are archived (Registry::ArchiveEndedSessions).
  void ExpireSilentAgents(int64_t now_ms);
  // Closes the event streams and stops both listeners (once).
  void Stop();

 private:
  // The journal's readings after a restart, a page per Turn.
  class Republisher {
   public:
    static constexpr size_t kPage = 1000;  // readings per turn (a turn is at most 200 ms)
    void Next(Publisher& publisher, Registry& registry);
    void Fail(Registry& registry, const Status& s);
    std::vector<msg::Measurement> readings;

   private:
    size_t next_ = 0;
    bool done_ = false;
  };

  GatewayService(const GatewayOptions& options, const GatewayWriters& writers);
  Status Init(std::ostream& out);
  Status MakeListeners(const Certificate& certificate);
  Status MakeRegistry(const Certificate& certificate, int http_port, int https_port);
  void Serve(int http_port, int https_port);

  GatewayOptions options_;
  std::string data_dir_, webapp_dir_;
  GatewayWriters writers_;
  DdsPublisher publisher_;
  std::unique_ptr<GatewayStore> store_;
  std::unique_ptr<EventHub> hub_;
  std::unique_ptr<Registry> registry_;
  RegistryOptions registry_options_;
  Republisher republish_;
  std::unique_ptr<ConnectionGuard> https_guard_, http_guard_;
  std::unique_ptr<GuardedServer> http_;
  std::unique_ptr<GuardedSslServer> https_;
  std::vector<Route> routes_;  // what both listeners serve, for listening.json
  std::thread http_thread_, https_thread_;
  std::string status_id_;
  bool presence_ok_ = true;  // a lapse is logged once, not every turn
  bool stopped_ = false;
};

}  // namespace bionic::gateway
