#include "gateway/gateway_node.h"

#include <unistd.h>

#include <arpa/inet.h>
#include <sys/socket.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>

#include <httplib.h>

#include "core/atomic_file.h"
#include "core/clock.h"
#include "core/data_dir.h"
#include "core/log.h"
#include "dds/service_status.h"
#include "dds/wakeup.h"
#include "gateway/certificate.h"
#include "gateway/connection_guard.h"
#include "gateway/http_api.h"
#include "gateway/secrets.h"
#include "gateway/session_routes.h"

namespace bionic::gateway {

namespace fs = std::filesystem;

bool GatewayOptions::IsValid(std::string* error) const {
  if (https_port < 0 || https_port > 65535 || http_port < 0 || http_port > 65535) {
    *error = "ports must be in [0, 65535] (0: choose one)";
    return false;
  }
  if (worker_threads < 8) {
    *error = "the gateway needs at least 8 worker threads";
    return false;
  }
  if (!(rate_per_s > 0.0) || rate_burst < 1.0) {
    *error = "the request rate must be > 0 per second, with bursts of at least 1";
    return false;
  }
  if (max_connections_per_ip < 1 || request_timeout_ms < 1000) {
    *error = "at least 1 connection per address and a request timeout of at least 1000 ms";
    return false;
  }
  if (agent_silence_s < 10) {
    *error = "the agent silence must be at least 10 s";
    return false;
  }
  return true;
}

namespace {

class DdsPublisher : public Publisher {
 public:
  DdsPublisher(dds::Writer<msg::SessionConfig>* configs, dds::Writer<msg::AgentState>* states,
               dds::Writer<msg::Measurement>* readings)
      : configs_(configs), states_(states), readings_(readings) {}

  Status Publish(const Outbox& out) override {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const msg::SessionConfig& c : out.configs) BIONIC_RETURN_IF_ERROR(configs_->Write(c));
    for (const msg::AgentState& s : out.states) BIONIC_RETURN_IF_ERROR(states_->Write(s));
    for (const msg::Measurement& m : out.readings) BIONIC_RETURN_IF_ERROR(readings_->Write(m));
    return Status::Ok();
  }

 private:
  std::mutex mutex_;
  dds::Writer<msg::SessionConfig>* configs_;
  dds::Writer<msg::AgentState>* states_;
  dds::Writer<msg::Measurement>* readings_;
};

// Binds `server` (port 0: any) and returns the port, or 0 on failure.
int Bind(httplib::Server& server, const std::string& host, int port) {
  // Debian's cpp-httplib 0.11 is compiled with a listen backlog of 5: a crowd of phones joining
  // at once (the QR code going round) overflows it and waits for SYN retries (1 s, then 3 s).
  // The listening socket is caught in the socket-options hook and given a longer backlog.
  auto listener = std::make_shared<int>(-1);
  server.set_socket_options([listener](socket_t sock) {
    httplib::default_socket_options(sock);
    *listener = sock;
  });
  const int bound =
      port == 0 ? server.bind_to_any_port(host) : (server.bind_to_port(host, port) ? port : 0);
  if (bound > 0 && *listener >= 0) ::listen(*listener, 256);
  return bound;
}

// The journal's readings after a restart, a page per turn of the node loop.
class RepublishPages {
 public:
  static constexpr size_t kPage = 1000;  // readings per turn (a turn is at most 200 ms)
  RepublishPages(Publisher* publisher, Registry* registry, std::vector<msg::Measurement> readings)
      : publisher_(publisher), registry_(registry), readings_(std::move(readings)) {}
  void Next() {
    if (done_ || next_ >= readings_.size()) return;
    Outbox page;
    const size_t end = std::min(readings_.size(), next_ + kPage);
    page.readings.assign(readings_.begin() + static_cast<std::ptrdiff_t>(next_),
                         readings_.begin() + static_cast<std::ptrdiff_t>(end));
    if (const Status s = publisher_->Publish(page); !s.ok()) return Fail(s);
    next_ = end;
    if (next_ == readings_.size()) {
      BIONIC_LOG(Info) << "republished " << readings_.size() << " journaled readings";
      done_ = true;
      readings_ = {};
    }
  }
  void Fail(const Status& s) {
    BIONIC_LOG(Error) << "republishing the journal: " << s.ToString();
    registry_->set_recovery_problem("republishing the journal after the restart failed: " +
                                    s.message());
    done_ = true;
  }

 private:
  Publisher* publisher_;
  Registry* registry_;
  std::vector<msg::Measurement> readings_;
  size_t next_ = 0;
  bool done_ = false;
};

}  // namespace

Status RunGatewayNode(dds::Participant& participant, const GatewayOptions& options,
                      const std::function<bool()>& stop, std::ostream& out) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  const std::string data_dir = options.data_dir.empty() ? DefaultGatewayDir() : options.data_dir;
  std::error_code ec;
  fs::create_directories(data_dir, ec);
  if (ec) return Status::Unavailable("cannot create " + data_dir);
  const std::string webapp = options.webapp_dir.empty() ? BIONIC_WEBAPP_DIR : options.webapp_dir;
  if (!fs::is_directory(webapp)) {
    BIONIC_LOG(Warning) << "web app folder " << webapp << " is missing: only the API is served";
  }
  auto store = GatewayStore::Open((fs::path(data_dir) / "gateway.sqlite").string());
  if (!store.ok()) return store.status();

  Certificate certificate;
  if (options.https) {
    std::vector<std::string> dns = {HostName()}, ips = LocalIpv4Addresses();
    if (!options.public_host.empty()) {
      in_addr parsed;
      (inet_pton(AF_INET, options.public_host.c_str(), &parsed) == 1 ? ips : dns)
          .push_back(options.public_host);
    }
    auto made = LoadOrCreateCertificate(data_dir, dns, ips);
    if (!made.ok()) return made.status();
    certificate = *made;
    if (!options.public_host.empty() &&
        std::find(certificate.names.begin(), certificate.names.end(), options.public_host) ==
            certificate.names.end()) {
      // Remaking it would change the fingerprint phones have already accepted.
      BIONIC_LOG(Warning) << "the certificate in " << data_dir << " does not name "
                          << options.public_host
                          << "; phones will warn about the name. Delete gateway-cert.pem to "
                             "make one that does";
    }
  }

  auto configs = participant.CreateWriter<msg::SessionConfig>();
  auto states = participant.CreateWriter<msg::AgentState>();
  auto readings = participant.CreateWriter<msg::Measurement>();
  auto maps = participant.CreateReader<msg::MapEstimate>();
  auto goals = participant.CreateReader<msg::GoalAssignment>();
  auto all_readings = participant.CreateReader<msg::Measurement>();
  auto statuses = participant.CreateReader<msg::ServiceStatus>();
  auto own_status = participant.CreateWriter<msg::ServiceStatus>();
  for (const Status& s :
       {configs.status(), states.status(), readings.status(), maps.status(), goals.status(),
        all_readings.status(), statuses.status(), own_status.status()}) {
    BIONIC_RETURN_IF_ERROR(s);
  }
  DdsPublisher publisher(configs->get(), states->get(), readings->get());

  // Next to HTTPS, the loopback listener only serves this laptop's dashboards and tools.
  ConnectionLimits https_limits, http_limits;
  https_limits.max_connections = options.worker_threads;
  https_limits.max_connections_per_ip = options.max_connections_per_ip;
  https_limits.request_timeout = std::chrono::milliseconds(options.request_timeout_ms);
  http_limits = https_limits;
  if (options.https) http_limits.max_connections = std::max(16, options.worker_threads / 4);
  ConnectionGuard https_guard(https_limits), http_guard(http_limits);
  GuardedServer http(&http_guard);
  std::unique_ptr<GuardedSslServer> https;
  if (options.https) {
    https = std::make_unique<GuardedSslServer>(certificate.cert_path.c_str(),
                                               certificate.key_path.c_str(), &https_guard);
    if (!https->is_valid())
      return Status::Internal("the HTTPS server could not load its certificate");
    // TLS 1.2 with forward-secret AEAD suites only (no CBC), and TLS 1.3.
    SSL_CTX* ctx = https->ssl_context();
    if (SSL_CTX_set_min_proto_version(ctx, TLS1_2_VERSION) != 1 ||
        SSL_CTX_set_cipher_list(ctx, "ECDHE+AESGCM:ECDHE+CHACHA20") != 1) {
      return Status::Internal("OpenSSL refused the gateway's TLS settings");
    }
  }
  // Headers and body go out as separate writes: with Nagle's algorithm the second would wait
  // for the peer's delayed ACK (40 ms on Linux). Set before binding: it is a listener option.
  http.set_tcp_nodelay(true);
  if (https) https->set_tcp_nodelay(true);
  const int http_port = Bind(http, "127.0.0.1", options.http_port);
  if (http_port == 0) {
    return Status::Unavailable("cannot listen on 127.0.0.1:" + std::to_string(options.http_port));
  }
  const int https_port = https ? Bind(*https, options.bind_address, options.https_port) : 0;
  if (https && https_port == 0) {
    return Status::Unavailable("cannot listen on " + options.bind_address + ":" +
                               std::to_string(options.https_port));
  }

  RegistryOptions registry_options;
  std::string host = options.public_host;
  if (host.empty()) {
    const std::vector<std::string> ips = LocalIpv4Addresses();
    host = ips.empty() ? HostName() : ips.front();
  }
  registry_options.public_base_url = https ? "https://" + host + ":" + std::to_string(https_port)
                                           : "http://127.0.0.1:" + std::to_string(http_port);
  registry_options.admin_token =
      options.admin_token.empty() ? RandomToken(16) : options.admin_token;
  if (options.laptop_key.empty()) {
    auto key = LoadOrCreateSecret(LaptopKeyPath(data_dir));
    if (!key.ok()) return key.status();
    registry_options.laptop_key = *key;
  } else {
    registry_options.laptop_key = options.laptop_key;
  }
  auto join_key = LoadOrCreateSecret((fs::path(data_dir) / "join.key").string());
  if (!join_key.ok()) return join_key.status();
  registry_options.join_key = *join_key;
  registry_options.agent_silence_ms = static_cast<int64_t>(options.agent_silence_s) * 1000;
  registry_options.rate_per_s = options.rate_per_s;
  registry_options.rate_burst = options.rate_burst;
  EventHub hub(static_cast<uint64_t>(NowUnixMs()) * 1000);
  Outbox recovered;
  auto registry = Registry::Create(&*store, &hub, registry_options, &recovered);
  if (!registry.ok()) return registry.status();
  (*registry)->set_certificate_sha256(certificate.sha256);
  // What was accepted is bounded below the DDS histories (RegistryOptions), so this fits; if
  // it still fails the gateway serves on and says so in /healthz rather than exiting, since a
  // restart would fail the same way. The sessions go out now; the journal's readings in pages
  // from the loop below, so a big journal neither delays the listeners nor floods the writer.
  RepublishPages republish(&publisher, registry->get(), std::move(recovered.readings));
  recovered.readings.clear();
  if (const Status s = publisher.Publish(recovered); !s.ok()) republish.Fail(s);

  HttpApiOptions http_api, https_api;
  http_api.webapp_dir = webapp;
  http_api.streams = std::make_shared<StreamCounter>(512, 4, 32);
  http_api.all_guards = {&https_guard, &http_guard};
  if (!https) http_api.all_guards = {&http_guard};
  https_api = http_api;
  http_api.loopback_listener = true;
  http_api.port = http_port;
  http_api.guard = &http_guard;
  https_api.https = true;
  https_api.port = https_port;
  https_api.guard = &https_guard;
  for (httplib::Server* server :
       {static_cast<httplib::Server*>(&http), static_cast<httplib::Server*>(https.get())}) {
    if (server == nullptr) continue;
    ConnectionGuard* guard = server == &http ? &http_guard : &https_guard;
    server->new_task_queue = [guard] { return guard->NewTaskQueue(); };
    server->set_keep_alive_max_count(1000);
    // Per read; the guard bounds the whole head and body.
    const int timeout_s = std::max(1, options.request_timeout_ms / 1000);
    server->set_read_timeout(timeout_s, 0);
    server->set_keep_alive_timeout(std::min(5, timeout_s));
    RegisterSessionRoutes(*server, **registry, publisher);
    RegisterRoutes(*server, **registry, hub, publisher, server == &http ? http_api : https_api);
  }
  std::thread http_thread([&] { http.listen_after_bind(); });
  std::thread https_thread;
  if (https) https_thread = std::thread([&] { https->listen_after_bind(); });

  out << "gateway: http://127.0.0.1:" << http_port << "\n"
      << "gateway: laptop key in " << LaptopKeyPath(data_dir) << "\n";
  if (https) {
    out << "gateway: https://" << options.bind_address << ":" << https_port << "\n"
        << "gateway: phones join at " << registry_options.public_base_url << "/app/\n"
        << "gateway: certificate SHA-256 " << certificate.sha256 << "\n";
  }
  out << "gateway: admin token " << registry_options.admin_token << "\n" << std::flush;
  // For tools (the benchmark, scripts): where it listens, in a form made to be read, written
  // whole once both listeners are bound.
  const std::string listening = (fs::path(data_dir) / "listening.json").string();
  const Status announced = WriteFileAtomically(
      listening, "{\"pid\": " + std::to_string(::getpid()) +
                     ", \"http\": " + std::to_string(http_port) +
                     ", \"https\": " + std::to_string(https ? https_port : 0) + "}\n");
  if (!announced.ok()) BIONIC_LOG(Warning) << "announcing the ports: " << announced.ToString();
  if (options.on_listening) options.on_listening(http_port, https_port);

  dds::Wakeup wakeup;
  (*maps)->SetDataCallback(wakeup.Callback());
  (*goals)->SetDataCallback(wakeup.Callback());
  (*all_readings)->SetDataCallback(wakeup.Callback());
  const std::string own_readings = (*readings)->guid();
  auto last_expiry = std::chrono::steady_clock::now();
  auto last_status = last_expiry - std::chrono::seconds(10);
  const std::string status_id = dds::ServiceId("gateway");
  bool presence_ok = true;  // logged once per lapse, not every turn
  while (!stop()) {
    wakeup.Wait(std::chrono::milliseconds(200));
    for (auto& s : (*maps)->Take()) {
      if (s.meta.valid_data) (*registry)->OnMap(s.data);
    }
    for (auto& s : (*goals)->Take()) {
      if (s.meta.valid_data) (*registry)->OnGoal(s.data);
    }
    for (auto& s : (*all_readings)->Take()) {
      // A phone's reading coming back from another writer is the recorder's mirror of it.
      if (s.meta.valid_data) (*registry)->OnReading(s.data, s.meta.writer_guid != own_readings);
    }
    (*registry)->FlushAcknowledgments();
    const int64_t now_ms = NowUnixMs();
    for (auto& s : (*statuses)->Take()) {
      if (s.meta.valid_data) (*registry)->OnServiceSeen(s.data.kind(), now_ms);
    }
    (*registry)->FlushAgentEvents(now_ms);
    republish.Next();
    if (std::chrono::steady_clock::now() - last_status > std::chrono::seconds(1)) {
      // `bionic status` shows the gateway with its bounds: each one's use and maximum.
      std::map<std::string, uint64_t> counters;
      std::string detail;
      const api::Health health = (*registry)->Health(now_ms);
      for (const api::Limit& l : health.limits()) {
        counters[l.name()] = l.used();
        counters[l.name() + "Max"] = l.max();
      }
      for (const auto& [name, guard] :
           {std::pair<std::string, ConnectionGuard*>{"https", &https_guard},
            {"http", &http_guard}}) {
        const ConnectionStats c = guard->stats();
        counters[name + "Connections"] = static_cast<uint64_t>(c.open);
        counters[name + "Refused"] = c.refused_total + c.refused_per_ip;
        counters[name + "Cut"] = c.cut_slow + c.cut_large;
      }
      for (const std::string& p : health.problems()) detail += (detail.empty() ? "" : "; ") + p;
      (void)(*own_status)
          ->Write(dds::MakeServiceStatus(status_id, "gateway", {}, counters, detail));
      last_status = std::chrono::steady_clock::now();
    }
    // The phones' presence (AgentState liveliness) rides on this process staying alive.
    if (const Status alive = (*states)->AssertLiveliness(); !alive.ok() && presence_ok) {
      BIONIC_LOG(Warning) << "keeping the phones' presence: " << alive.ToString();
      presence_ok = false;
    } else if (alive.ok()) {
      presence_ok = true;
    }
    if (std::chrono::steady_clock::now() - last_expiry > std::chrono::seconds(5)) {
      Outbox leaving;
      (*registry)->ExpireSilentAgents(now_ms, &leaving);
      if (!leaving.states.empty()) {
        if (const Status s = publisher.Publish(leaving); !s.ok())
          BIONIC_LOG(Warning) << "announcing agents that left: " << s.ToString();
      }
      last_expiry = std::chrono::steady_clock::now();
    }
  }
  hub.Close();
  http.stop();
  if (https) https->stop();
  http_thread.join();
  if (https_thread.joinable()) https_thread.join();
  return Status::Ok();
}

}  // namespace bionic::gateway
