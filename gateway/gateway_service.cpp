#include "gateway/gateway_service.h"

#include <unistd.h>

#include <arpa/inet.h>
#include <sys/socket.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <utility>

#include <httplib.h>

#include "core/atomic_file.h"
#include "core/clock.h"
#include "core/data_dir.h"
#include "core/log.h"
#include "core/options_check.h"
#include "core/subprocess.h"
#include "dds/service_status.h"
#include "gateway/secrets.h"
#include "gateway/session_routes.h"

namespace bionic::gateway {

namespace fs = std::filesystem;

bool GatewayOptions::IsValid(std::string* error) const {
  return OptionsCheck("GatewayOptions", error)
      .Range("https_port", https_port, 0, 65535)
      .Range("http_port", http_port, 0, 65535)
      .AtLeast("worker_threads", worker_threads, 8)
      .Positive("rate_per_s", rate_per_s)
      .AtLeast("rate_burst", rate_burst, 1)
      .AtLeast("max_connections_per_ip", max_connections_per_ip, 1)
      .AtLeast("request_timeout_ms", request_timeout_ms, 1000)
      .AtLeast("agent_silence_s", agent_silence_s, 10)
      .AtLeast("kriging_memory_mib", static_cast<double>(kriging_memory_mib), 64)
      .ok();
}

Status DdsPublisher::Publish(const Outbox& out) {
  MutexLock lock(&mutex_);
  for (const msg::SessionConfig& c : out.configs)
    BIONIC_RETURN_IF_ERROR(writers_.configs->Write(c));
  for (const msg::AgentState& s : out.states) BIONIC_RETURN_IF_ERROR(writers_.states->Write(s));
  for (const msg::Measurement& m : out.readings) {
    BIONIC_RETURN_IF_ERROR(writers_.readings->Write(m));
  }
  // Instances this writer never wrote (a simulated agent's reading, an agent that never sent a
  // fix) are refused by DDS, and there is nothing to release for them.
  for (const RetiredSession& r : out.retired) {
    msg::SessionConfig config;
    config.session_id(r.session_id);
    (void)writers_.configs->Unregister(config);
    msg::Measurement reading;
    reading.session_id(r.session_id);
    for (const std::string& id : r.measurement_ids) {
      reading.measurement_id(id);
      (void)writers_.readings->Unregister(reading);
    }
    msg::AgentState state;
    state.session_id(r.session_id);
    for (const std::string& id : r.agent_ids) {
      state.agent_id(id);
      (void)writers_.states->Unregister(state);
    }
  }
  return Status::Ok();
}

namespace {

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

StatusOr<Certificate> MakeCertificate(const GatewayOptions& options, const std::string& data_dir) {
  std::vector<std::string> dns = {HostName()}, ips = LocalIpv4Addresses();
  if (!options.public_host.empty()) {
    in_addr parsed;
    (inet_pton(AF_INET, options.public_host.c_str(), &parsed) == 1 ? ips : dns)
        .push_back(options.public_host);
  }
  auto certificate = LoadOrCreateCertificate(data_dir, dns, ips);
  if (!certificate.ok()) return certificate.status();
  const std::vector<std::string>& names = certificate->names;
  if (!options.public_host.empty() &&
      std::find(names.begin(), names.end(), options.public_host) == names.end()) {
    // Remaking it would change the fingerprint phones have already accepted.
    BIONIC_LOG(Warning) << "the certificate in " << data_dir << " does not name "
                        << options.public_host
                        << "; phones will warn about the name. Delete gateway-cert.pem to "
                           "make one that does";
  }
  return certificate;
}

}  // namespace

void GatewayService::Republisher::Next(Publisher& publisher, Registry& registry) {
  if (done_ || next_ >= readings.size()) return;
  Outbox page;
  const size_t end = std::min(readings.size(), next_ + kPage);
  page.readings.assign(readings.begin() + static_cast<std::ptrdiff_t>(next_),
                       readings.begin() + static_cast<std::ptrdiff_t>(end));
  if (const Status s = publisher.Publish(page); !s.ok()) return Fail(registry, s);
  next_ = end;
  if (next_ == readings.size()) {
    BIONIC_LOG(Info) << "republished " << readings.size() << " journaled readings";
    done_ = true;
    readings = {};
  }
}

void GatewayService::Republisher::Fail(Registry& registry, const Status& s) {
  BIONIC_LOG(Error) << "republishing the journal: " << s.ToString();
  registry.set_recovery_problem("republishing the journal after the restart failed: " +
                                s.message());
  done_ = true;
}

GatewayService::GatewayService(const GatewayOptions& options, const GatewayWriters& writers)
    : options_(options),
      writers_(writers),
      publisher_(writers),
      status_id_(dds::ServiceId("gateway")) {}

StatusOr<std::unique_ptr<GatewayService>> GatewayService::Start(const GatewayOptions& options,
                                                                const GatewayWriters& writers,
                                                                std::ostream& out) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  if (!writers.configs || !writers.states || !writers.readings) {
    return Status::InvalidArgument("the gateway needs its three DDS writers");
  }
  std::unique_ptr<GatewayService> service(new GatewayService(options, writers));
  BIONIC_RETURN_IF_ERROR(service->Init(out));
  return service;
}

Status GatewayService::Init(std::ostream& out) {
  data_dir_ = options_.data_dir.empty() ? DefaultGatewayDir() : options_.data_dir;
  std::error_code ec;
  fs::create_directories(data_dir_, ec);
  if (ec) return Status::Unavailable("cannot create " + data_dir_);
  webapp_dir_ = options_.webapp_dir;
  if (webapp_dir_.empty()) {
    // Installed (the .deb: /usr/share/bionic-swarm/webapp), else the source tree it was built in.
    webapp_dir_ = InstalledDataPath(SelfExecutable(), "webapp");
    if (webapp_dir_.empty()) webapp_dir_ = BIONIC_WEBAPP_DIR;
  }
  if (!fs::is_directory(webapp_dir_)) {
    BIONIC_LOG(Warning) << "web app folder " << webapp_dir_
                        << " is missing: only the API is served";
  }
  auto store = GatewayStore::Open((fs::path(data_dir_) / "gateway.sqlite").string());
  if (!store.ok()) return store.status();
  store_ = std::make_unique<GatewayStore>(std::move(store).value());
  Certificate certificate;
  if (options_.https) {
    auto made = MakeCertificate(options_, data_dir_);
    if (!made.ok()) return made.status();
    certificate = *made;
  }
  BIONIC_RETURN_IF_ERROR(MakeListeners(certificate));
  // Headers and body go out as separate writes: with Nagle's algorithm the second would wait
  // for the peer's delayed ACK (40 ms on Linux). Set before binding: it is a listener option.
  http_->set_tcp_nodelay(true);
  if (https_) https_->set_tcp_nodelay(true);
  const int http_port = Bind(*http_, "127.0.0.1", options_.http_port);
  if (http_port == 0) {
    return Status::Unavailable("cannot listen on 127.0.0.1:" + std::to_string(options_.http_port));
  }
  const int https_port = https_ ? Bind(*https_, options_.bind_address, options_.https_port) : 0;
  if (https_ && https_port == 0) {
    return Status::Unavailable("cannot listen on " + options_.bind_address + ":" +
                               std::to_string(options_.https_port));
  }
  BIONIC_RETURN_IF_ERROR(MakeRegistry(certificate, http_port, https_port));
  Serve(http_port, https_port);

  out << "gateway: http://127.0.0.1:" << http_port << "\n"
      << "gateway: laptop key in " << LaptopKeyPath(data_dir_) << "\n";
  if (https_) {
    out << "gateway: https://" << options_.bind_address << ":" << https_port << "\n"
        << "gateway: phones join at " << registry_options_.public_base_url << "/app/\n"
        << "gateway: certificate SHA-256 " << certificate.sha256 << "\n";
  }
  out << "gateway: admin token " << registry_options_.admin_token << "\n" << std::flush;
  // For tools (the benchmark, scripts, the API's conformance test): where it listens and what it
  // serves, in a form made to be read, written whole once both listeners are bound.
  const std::string listening = (fs::path(data_dir_) / "listening.json").string();
  const Status announced =
      WriteFileAtomically(listening, "{\"pid\": " + std::to_string(::getpid()) +
                                         ", \"http\": " + std::to_string(http_port) +
                                         ", \"https\": " + std::to_string(https_ ? https_port : 0) +
                                         ", \"routes\": " + RoutesJson(routes_) + "}\n");
  if (!announced.ok()) BIONIC_LOG(Warning) << "announcing the ports: " << announced.ToString();
  if (options_.on_listening) options_.on_listening(http_port, https_port);
  return Status::Ok();
}

Status GatewayService::MakeListeners(const Certificate& certificate) {
  // Next to HTTPS, the loopback listener only serves this laptop's dashboards and tools.
  ConnectionLimits https_limits, http_limits;
  https_limits.max_connections = options_.worker_threads;
  https_limits.max_connections_per_ip = options_.max_connections_per_ip;
  https_limits.request_timeout = std::chrono::milliseconds(options_.request_timeout_ms);
  http_limits = https_limits;
  if (options_.https) http_limits.max_connections = std::max(16, options_.worker_threads / 4);
  https_guard_ = std::make_unique<ConnectionGuard>(https_limits);
  http_guard_ = std::make_unique<ConnectionGuard>(http_limits);
  http_ = std::make_unique<GuardedServer>(http_guard_.get());
  if (!options_.https) return Status::Ok();
  https_ = std::make_unique<GuardedSslServer>(certificate.cert_path.c_str(),
                                              certificate.key_path.c_str(), https_guard_.get());
  if (!https_->is_valid())
    return Status::Internal("the HTTPS server could not load its certificate");
  // TLS 1.2 with forward-secret AEAD suites only (no CBC), and TLS 1.3.
  SSL_CTX* ctx = https_->ssl_context();
  if (SSL_CTX_set_min_proto_version(ctx, TLS1_2_VERSION) != 1 ||
      SSL_CTX_set_cipher_list(ctx, "ECDHE+AESGCM:ECDHE+CHACHA20") != 1) {
    return Status::Internal("OpenSSL refused the gateway's TLS settings");
  }
  return Status::Ok();
}

Status GatewayService::MakeRegistry(const Certificate& certificate, int http_port, int https_port) {
  RegistryOptions& r = registry_options_;
  std::string host = options_.public_host;
  const std::vector<std::string> ips = LocalIpv4Addresses();
  if (host.empty()) host = ips.empty() ? HostName() : ips.front();
  if (https_) r.join_host_warning = JoinHostWarning(options_.public_host, ips, HostName());
  if (!r.join_host_warning.empty()) BIONIC_LOG(Warning) << r.join_host_warning;
  r.public_base_url = https_ ? "https://" + host + ":" + std::to_string(https_port)
                             : "http://127.0.0.1:" + std::to_string(http_port);
  r.admin_token = options_.admin_token.empty() ? RandomToken(16) : options_.admin_token;
  if (options_.laptop_key.empty()) {
    auto key = LoadOrCreateSecret(LaptopKeyPath(data_dir_));
    if (!key.ok()) return key.status();
    r.laptop_key = *key;
  } else {
    r.laptop_key = options_.laptop_key;
  }
  auto join_key = LoadOrCreateSecret((fs::path(data_dir_) / "join.key").string());
  if (!join_key.ok()) return join_key.status();
  r.join_key = *join_key;
  r.agent_silence_ms = static_cast<int64_t>(options_.agent_silence_s) * 1000;
  r.rate_per_s = options_.rate_per_s;
  r.rate_burst = options_.rate_burst;
  r.kriging_budget.memory_mib = options_.kriging_memory_mib;
  hub_ = std::make_unique<EventHub>(static_cast<uint64_t>(NowUnixMs()) * 1000);
  Outbox recovered;
  auto registry = Registry::Create(store_.get(), hub_.get(), r, &recovered);
  if (!registry.ok()) return registry.status();
  registry_ = std::move(registry).value();
  registry_->set_certificate_sha256(certificate.sha256);
  // What was accepted is bounded below the DDS histories (RegistryOptions), so this fits; if
  // it still fails the gateway serves on and says so in /healthz rather than exiting, since a
  // restart would fail the same way. The sessions go out now; the journal's readings in pages
  // from Turn, so a big journal neither delays the listeners nor floods the writer.
  republish_.readings = std::move(recovered.readings);
  recovered.readings.clear();
  if (const Status s = publisher_.Publish(recovered); !s.ok()) republish_.Fail(*registry_, s);
  return Status::Ok();
}

void GatewayService::Serve(int http_port, int https_port) {
  HttpApiOptions http_api, https_api;
  http_api.webapp_dir = webapp_dir_;
  http_api.streams = std::make_shared<StreamCounter>(512, 4, 32, 192);
  http_api.all_guards = {https_guard_.get(), http_guard_.get()};
  if (!https_) http_api.all_guards = {http_guard_.get()};
  https_api = http_api;
  http_api.loopback_listener = true;
  http_api.port = http_port;
  http_api.guard = http_guard_.get();
  https_api.https = true;
  https_api.port = https_port;
  https_api.guard = https_guard_.get();
  for (httplib::Server* server :
       {static_cast<httplib::Server*>(http_.get()), static_cast<httplib::Server*>(https_.get())}) {
    if (server == nullptr) continue;
    const bool loopback = server == http_.get();
    ConnectionGuard* guard = loopback ? http_guard_.get() : https_guard_.get();
    server->new_task_queue = [guard] { return guard->NewTaskQueue(); };
    server->set_keep_alive_max_count(1000);
    // Per read; the guard bounds the whole head and body.
    const int timeout_s = std::max(1, options_.request_timeout_ms / 1000);
    server->set_read_timeout(timeout_s, 0);
    server->set_keep_alive_timeout(std::min(5, timeout_s));
    // Both listeners serve the same routes.
    routes_ =
        RegisterRoutes(*server, *registry_, *hub_, publisher_, loopback ? http_api : https_api);
  }
  http_thread_ = std::thread([this] { http_->listen_after_bind(); });
  if (https_) https_thread_ = std::thread([this] { https_->listen_after_bind(); });
}

GatewayService::~GatewayService() { Stop(); }

void GatewayService::Stop() {
  if (stopped_) return;
  stopped_ = true;
  if (hub_) hub_->Close();
  if (http_) http_->stop();
  if (https_) https_->stop();
  if (http_thread_.joinable()) http_thread_.join();
  if (https_thread_.joinable()) https_thread_.join();
}

void GatewayService::Turn(int64_t now_ms) {
  registry_->FlushAcknowledgments();
  registry_->FlushAgentEvents(now_ms);
  republish_.Next(publisher_, *registry_);
  // The phones' presence (AgentState liveliness) rides on this process staying alive.
  if (const Status alive = writers_.states->AssertLiveliness(); !alive.ok() && presence_ok_) {
    BIONIC_LOG(Warning) << "keeping the phones' presence: " << alive.ToString();
    presence_ok_ = false;
  } else if (alive.ok()) {
    presence_ok_ = true;
  }
}

msg::ServiceStatus GatewayService::Heartbeat(int64_t now_ms) const {
  // `bionic status` shows the gateway with its bounds: each one's use and maximum.
  std::map<std::string, uint64_t> counters;
  std::string detail;
  const api::Health health = registry_->Health(now_ms);
  for (const api::Limit& l : health.limits()) {
    counters[l.name()] = l.used();
    counters[l.name() + "Max"] = l.max();
  }
  for (const auto& [name, guard] :
       {std::pair<std::string, const ConnectionGuard*>{"https", https_guard_.get()},
        {"http", http_guard_.get()}}) {
    const ConnectionStats c = guard->stats();
    counters[name + "Connections"] = static_cast<uint64_t>(c.open);
    counters[name + "Refused"] = c.refused_total + c.refused_per_ip;
    counters[name + "Cut"] = c.cut_slow + c.cut_large;
  }
  for (const std::string& p : health.problems()) detail += (detail.empty() ? "" : "; ") + p;
  msg::ServiceStatus status = dds::MakeServiceStatus(status_id_, "gateway", {}, counters, detail);
  status.claims(registry_->MapClaims());
  return status;
}

void GatewayService::ExpireSilentAgents(int64_t now_ms) {
  Outbox leaving;
  registry_->ExpireSilentAgents(now_ms, &leaving);
  registry_->ArchiveEndedSessions(now_ms, &leaving);
  if (leaving.states.empty() && leaving.retired.empty()) return;
  if (const Status s = publisher_.Publish(leaving); !s.ok())
    BIONIC_LOG(Warning) << "announcing agents that left: " << s.ToString();
}

}  // namespace bionic::gateway
