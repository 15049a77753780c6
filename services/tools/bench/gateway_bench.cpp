#include "bench/gateway_bench.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "core/clock.h"
#include "core/data_dir.h"
#include "core/geo.h"
#include "core/random.h"
#include "core/subprocess.h"
#include "metrics/map_metrics.h"
#include "store/session_store.h"

namespace bionic::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr double kOriginLat = 40.7643, kOriginLon = -74.1712;

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

double ResidentMb(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  }
  return 0.0;
}

int Threads(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("Threads:", 0) == 0) return std::atoi(line.c_str() + 8);
  }
  return 0;
}

// User plus system CPU seconds a process has used (/proc/PID/stat fields 14 and 15).
double CpuSeconds(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const size_t close = text.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return 0.0;
  std::istringstream fields(text.substr(close + 2));
  std::string field;
  double ticks = 0.0;
  for (int k = 3; k <= 15 && fields >> field; ++k) {
    if (k >= 14) ticks += std::atof(field.c_str());
  }
  return ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// "p50 3.1 ms  p95 …": percentiles of a sample, or "none".
std::string Percentiles(const std::vector<double>& ms) {
  if (ms.empty()) return "none";
  char text[160];
  std::snprintf(text, sizeof text, "p50 %.1f ms, p95 %.1f ms, p99 %.1f ms, max %.1f ms",
                metrics::Percentile(ms, 50), metrics::Percentile(ms, 95),
                metrics::Percentile(ms, 99), *std::max_element(ms.begin(), ms.end()));
  return text;
}

std::unique_ptr<httplib::Client> MakeClient(bool https, int port) {
  const std::string scheme = https ? "https://" : "http://";
  auto client = std::make_unique<httplib::Client>(scheme + "127.0.0.1:" + std::to_string(port));
  client->enable_server_certificate_verification(false);  // the gateway's own self-signed one
  client->set_keep_alive(true);
  client->set_tcp_nodelay(true);  // as browsers do
  client->set_connection_timeout(10, 0);
  client->set_read_timeout(30, 0);
  return client;
}

httplib::Headers Bearer(const std::string& token) { return {{"Authorization", "Bearer " + token}}; }

// The ports from the gateway's listening.json (written whole once it listens), if it is there
// and written by `pid`.
bool ReadPorts(const std::string& path, int pid, bool https, int* http_port, int* https_port) {
  std::ifstream file(path);
  const json ports = json::parse(file, nullptr, /*allow_exceptions=*/false);
  if (!ports.is_object() || ports.value("pid", -1) != pid) return false;
  *http_port = ports.value("http", 0);
  *https_port = ports.value("https", 0);
  return *http_port > 0 && (!https || *https_port > 0);
}

// An event stream that reconnects with Last-Event-ID, as EventSource does, until stopped.
class EventStream {
 public:
  using Handler = std::function<void(const std::string& type, const std::string& data)>;
  EventStream(bool https, int port, std::string path, Handler handler)
      : client_(MakeClient(https, port)), path_(std::move(path)), handler_(std::move(handler)) {
    thread_ = std::thread([this] { Run(); });
  }
  ~EventStream() { Stop(); }
  void Stop() {
    stop_ = true;
    client_->stop();
    if (thread_.joinable()) thread_.join();
  }
  bool opened() const { return opened_; }
  int reconnects() const { return reconnects_; }

 private:
  void Run() {
    while (!stop_) {
      httplib::Headers headers;
      if (!last_id_.empty()) headers.emplace("Last-Event-ID", last_id_);
      std::string buffer;
      client_->Get(path_, headers, [&](const char* data, size_t length) {
        buffer.append(data, length);
        for (size_t end; (end = buffer.find("\n\n")) != std::string::npos;) {
          std::istringstream lines(buffer.substr(0, end));
          buffer.erase(0, end + 2);
          std::string type, payload;
          for (std::string line; std::getline(lines, line);) {
            if (line.rfind("id: ", 0) == 0) last_id_ = line.substr(4);
            if (line.rfind("event: ", 0) == 0) type = line.substr(7);
            if (line.rfind("data: ", 0) == 0) payload = line.substr(6);
          }
          opened_ = true;
          if (!type.empty()) handler_(type, payload);
        }
        return !stop_.load();
      });
      if (!stop_) {
        ++reconnects_;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    }
  }

  std::unique_ptr<httplib::Client> client_;
  std::string path_;
  Handler handler_;
  std::string last_id_;
  std::atomic<bool> stop_{false}, opened_{false};
  std::atomic<int> reconnects_{0};
  std::thread thread_;
};

struct Phone {
  std::string agent_id, token;
  std::vector<double> post_ms;  // accepted posts
  int accepted = 0, duplicates = 0, retries = 0;
  std::vector<std::string> refused;  // 4xx answers
  std::string last_reading;
  Clock::time_point last_sent;
  std::mutex mutex;                                // guards `goals`, written by the stream thread
  std::map<std::string, Clock::time_point> goals;  // forReadingId → when it arrived
  std::unique_ptr<EventStream> stream;
};

struct Dashboard {
  std::mutex mutex;
  std::map<std::string, int> seen;  // "agent:reading" → times seen
  std::vector<double> delivery_ms;
  std::unique_ptr<EventStream> stream;
};

}  // namespace

Status RunGatewayBench(const GatewayBenchOptions& o, std::ostream& out) {
  if (o.phones < 1 || o.readings_per_phone < 1 || o.dashboards < 0 || o.grid_cells < 2 ||
      !(o.cell_size_m > 0)) {
    return Status::InvalidArgument("phones and readings must be ≥ 1, the grid ≥ 2 cells");
  }
  // A connection that closes under a request shows up as a failed request, not as a SIGPIPE
  // (OpenSSL writes with plain write()).
  std::signal(SIGPIPE, SIG_IGN);
  const std::string exe = o.executable.empty() ? SelfExecutable() : o.executable;
  const fs::path dir =
      fs::temp_directory_path() / ("bionic_gateway_bench_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int domain = o.domain_id >= 0 ? o.domain_id : 170 + static_cast<int>(getpid() % 8);
  const std::vector<std::string> env = {"BIONIC_DOMAIN_ID=" + std::to_string(domain),
                                        "BIONIC_DDS_LOCALHOST=1", "BIONIC_LOG_LEVEL=warning"};
  const std::string store = (dir / "store.sqlite").string();
  Subprocess recorder({exe, "recorder", "--store", store}, env, (dir / "recorder.log").string());
  std::unique_ptr<Subprocess> kriging, planner;
  if (o.planning) {
    kriging = std::make_unique<Subprocess>(std::vector<std::string>{exe, "kriging"}, env,
                                           (dir / "kriging.log").string());
    planner = std::make_unique<Subprocess>(std::vector<std::string>{exe, "planner"}, env,
                                           (dir / "planner.log").string());
  }
  // No rate limit worth the name: the phones here post as fast as they are answered.
  std::vector<std::string> gateway_args = {
      exe,      "gateway",     "--bind", "127.0.0.1",  "--https-port",
      "0",      "--http-port", "0",      "--data-dir", (dir / "gateway").string(),
      "--rate", "100000"};
  if (!o.https) gateway_args.push_back("--no-https");
  const std::string gateway_log = (dir / "gateway.log").string();
  Subprocess gateway(gateway_args, env, gateway_log);
  const auto failed = [&](const std::string& what) {
    return Status::Unavailable(what + " (logs in " + dir.string() + ")");
  };

  int http_port = 0, https_port = 0;
  for (const auto until = Clock::now() + std::chrono::seconds(30);
       !ReadPorts((dir / "gateway" / "listening.json").string(), gateway.pid(), o.https, &http_port,
                  &https_port);) {
    if (Clock::now() > until || !gateway.running()) return failed("the gateway did not start");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const int phone_port = o.https ? https_port : http_port;
  auto admin = MakeClient(false, http_port);
  // The laptop's key, which the gateway wrote before it listened.
  std::string laptop_key;
  std::getline(std::ifstream(LaptopKeyPath((dir / "gateway").string())), laptop_key);
  admin->set_default_headers({{"Authorization", "Bearer " + laptop_key}});
  // The services announce themselves on DDS; the gateway's health says when it heard them.
  for (const auto until = Clock::now() + std::chrono::seconds(60);;) {
    auto health = admin->Get("/healthz");
    if (health && health->status == 200) {
      const json h = json::parse(health->body);
      bool ready = true;
      for (const auto& problem : h.value("problems", json::array())) {
        const std::string p = problem;
        ready = ready && !(p.find("recorder") != std::string::npos ||
                           (o.planning && (p.find("kriging") != std::string::npos ||
                                           p.find("planner") != std::string::npos)));
      }
      if (ready) break;
    }
    if (Clock::now() > until) return failed("the services did not come up");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }

  const json create = {{"name", "gateway bench"},
                       {"grid",
                        {{"originLatDeg", kOriginLat},
                         {"originLonDeg", kOriginLon},
                         {"cellSizeM", o.cell_size_m},
                         {"widthCells", o.grid_cells},
                         {"heightCells", o.grid_cells}}}};
  auto created = admin->Post("/api/v1/sessions", create.dump(), "application/json");
  if (!created || created->status != 201) return failed("creating the session failed");
  const json session = json::parse(created->body);
  const std::string session_id = session["session"]["sessionId"];
  const std::string join_token = session["joinToken"];
  const std::string base = "/api/v1/sessions/" + session_id;

  std::mutex sent_mutex;
  std::map<std::string, Clock::time_point> sent;  // "agent:reading" → when its post began

  std::vector<std::unique_ptr<Dashboard>> dashboards;
  for (int d = 0; d < o.dashboards; ++d) {
    auto dash = std::make_unique<Dashboard>();
    Dashboard* raw = dash.get();
    dash->stream = std::make_unique<EventStream>(
        false, http_port, base + "/events?token=" + join_token,
        [raw, &sent, &sent_mutex](const std::string& type, const std::string& data) {
          if (type != "reading") return;
          const auto now = Clock::now();
          const json r = json::parse(data);
          const std::string key = r.value("agentId", "") + ":" + r.value("readingId", "");
          double ms = -1;
          {
            std::lock_guard<std::mutex> lock(sent_mutex);
            auto found = sent.find(key);
            if (found != sent.end()) ms = Ms(now - found->second);
          }
          std::lock_guard<std::mutex> lock(raw->mutex);
          if (++raw->seen[key] == 1 && ms >= 0) raw->delivery_ms.push_back(ms);
        });
    dashboards.push_back(std::move(dash));
  }

  out << "gateway under load: " << o.phones << " phones over " << (o.https ? "HTTPS" : "HTTP")
      << " (each with its event stream), " << o.dashboards << " dashboards, "
      << o.readings_per_phone << " readings per phone; recorder"
      << (o.planning ? ", kriging, planner" : "") << "; " << o.grid_cells << "×" << o.grid_cells
      << " cells of " << o.cell_size_m << " m\n"
      << std::flush;

  // Joining: every phone at once, as after the QR code goes round.
  std::vector<std::unique_ptr<Phone>> phones;
  for (int p = 0; p < o.phones; ++p) phones.push_back(std::make_unique<Phone>());
  std::vector<double> join_ms(phones.size());
  std::atomic<int> join_failures{0};
  const auto join_start = Clock::now();
  {
    std::vector<std::thread> joining;
    for (size_t p = 0; p < phones.size(); ++p) {
      joining.emplace_back([&, p] {
        auto client = MakeClient(o.https, phone_port);
        const auto t0 = Clock::now();
        const json body = {{"displayName", "phone " + std::to_string(p + 1)}};
        auto r =
            client->Post(base + "/agents", Bearer(join_token), body.dump(), "application/json");
        join_ms[p] = Ms(Clock::now() - t0);
        if (!r || r->status != 201) {
          ++join_failures;
          return;
        }
        const json joined = json::parse(r->body);
        phones[p]->agent_id = joined["agentId"];
        phones[p]->token = joined["agentToken"];
      });
    }
    for (std::thread& t : joining) t.join();
  }
  if (join_failures > 0) return failed(std::to_string(join_failures.load()) + " joins failed");
  const double join_wall_ms = Ms(Clock::now() - join_start);
  for (auto& phone : phones) {
    Phone* raw = phone.get();
    phone->stream = std::make_unique<EventStream>(
        o.https, phone_port, base + "/events?token=" + phone->token,
        [raw](const std::string& type, const std::string& data) {
          if (type != "goal") return;
          const json g = json::parse(data);
          std::lock_guard<std::mutex> lock(raw->mutex);
          raw->goals.emplace(g.value("forReadingId", ""), Clock::now());
        });
  }
  for (const auto until = Clock::now() + std::chrono::seconds(30);;) {
    bool all = true;
    for (auto& phone : phones) all = all && phone->stream->opened();
    for (auto& dash : dashboards) all = all && dash->stream->opened();
    if (all) break;
    if (Clock::now() > until) return failed("event streams did not open");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  // Posting: each phone over its own keep-alive connection, a position then its readings, each
  // retried (same id, same bytes) on a transport error or a 5xx as the phone's outbox does.
  const LocalFrame frame(kOriginLat, kOriginLon);
  const double side_m = o.grid_cells * o.cell_size_m;
  const auto post_start = Clock::now();
  const double cpu_before = CpuSeconds(gateway.pid());
  {
    std::vector<std::thread> posting;
    for (size_t p = 0; p < phones.size(); ++p) {
      posting.emplace_back([&, p] {
        Phone& phone = *phones[p];
        Random random(Random::Derive(o.seed, p));
        auto client = MakeClient(o.https, phone_port);
        const auto fix = [&] {
          // Inside the field, a cell's width from its edges.
          const LatLon at =
              frame.ToWgs84(o.cell_size_m + random.Uniform() * (side_m - 2 * o.cell_size_m),
                            o.cell_size_m + random.Uniform() * (side_m - 2 * o.cell_size_m));
          return json{{"latDeg", at.lat_deg}, {"lonDeg", at.lon_deg}, {"accuracyM", 3.0}};
        };
        const json state = {{"fix", fix()}, {"stampUnixMs", std::to_string(NowUnixMs())}};
        client->Post(base + "/agents/" + phone.agent_id + "/state", Bearer(phone.token),
                     state.dump(), "application/json");
        for (int k = 1; k <= o.readings_per_phone; ++k) {
          // Built piecewise: GCC 12 warns falsely (-Wrestrict) on "p" + std::to_string(…).
          std::string reading_id = std::to_string(p + 1);
          reading_id.insert(0, 1, 'p');
          reading_id += '-';
          reading_id += std::to_string(k);
          json f = fix();
          double east, north;
          frame.ToLocal(f["latDeg"], f["lonDeg"], &east, &north);
          const json body = {{"readingId", reading_id},
                             {"takenUnixMs", std::to_string(NowUnixMs())},
                             {"fix", f},
                             {"value", 0.25 + 0.1 * std::sin(east / 17.0) * std::cos(north / 11.0)},
                             {"source", "manual"}};
          const std::string text = body.dump();
          const auto t0 = Clock::now();
          {
            std::lock_guard<std::mutex> lock(sent_mutex);
            sent[phone.agent_id + ":" + reading_id] = t0;
          }
          for (int attempt = 0;; ++attempt) {
            auto r =
                client->Post(base + "/measurements", Bearer(phone.token), text, "application/json");
            if (r && (r->status == 201 || r->status == 200)) {
              (r->status == 201 ? phone.accepted : phone.duplicates)++;
              phone.post_ms.push_back(Ms(Clock::now() - t0));
              phone.last_reading = reading_id;
              phone.last_sent = t0;
              break;
            }
            if (r && r->status >= 400 && r->status < 500 && r->status != 408 && r->status != 429) {
              phone.refused.push_back(std::to_string(r->status) + " " + r->body);
              break;
            }
            if (attempt == 10) {
              phone.refused.push_back("no answer after 10 retries");
              break;
            }
            ++phone.retries;
            std::this_thread::sleep_for(std::chrono::milliseconds(100 << std::min(attempt, 4)));
          }
        }
      });
    }
    for (std::thread& t : posting) t.join();
  }
  const double post_wall_ms = Ms(Clock::now() - post_start);
  const double post_cpu_s = CpuSeconds(gateway.pid()) - cpu_before;

  int accepted = 0, duplicates = 0, retries = 0, refused = 0;
  std::vector<double> post_ms;
  for (auto& phone : phones) {
    accepted += phone->accepted;
    duplicates += phone->duplicates;
    retries += phone->retries;
    refused += static_cast<int>(phone->refused.size());
    post_ms.insert(post_ms.end(), phone->post_ms.begin(), phone->post_ms.end());
  }
  const size_t expected = static_cast<size_t>(accepted);

  // Everything that follows from the posts: events, goals, the recorder's acknowledgments.
  uint32_t pending = 0;
  const auto settle_start = Clock::now();
  const auto deadline =
      settle_start + std::chrono::milliseconds(static_cast<int>(o.timeout_s * 1000));
  double settled_ms = -1;
  for (;;) {
    bool done = true;
    for (auto& dash : dashboards) {
      std::lock_guard<std::mutex> lock(dash->mutex);
      done = done && dash->seen.size() >= expected;
    }
    if (o.planning) {
      for (auto& phone : phones) {
        std::lock_guard<std::mutex> lock(phone->mutex);
        done = done && (phone->last_reading.empty() || phone->goals.count(phone->last_reading));
      }
    }
    auto health = admin->Get("/healthz");
    pending = health && health->status == 200
                  ? json::parse(health->body).value("journalPending", 0u)
                  : 1u;
    done = done && pending == 0;
    if (done) {
      settled_ms = Ms(Clock::now() - settle_start);
      break;
    }
    if (Clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const double gateway_mb = ResidentMb(gateway.pid());
  const int gateway_threads = Threads(gateway.pid());
  for (auto& phone : phones) phone->stream->Stop();
  for (auto& dash : dashboards) dash->stream->Stop();

  // What the gateway lists, paged as the dashboard pages it.
  std::map<std::string, int> listed;
  for (uint64_t after = 0;;) {
    auto r = admin->Get(base + "/readings?after=" + std::to_string(after) + "&limit=1000");
    if (!r || r->status != 200) return failed("listing the readings failed");
    const json page = json::parse(r->body);
    for (const auto& reading : page.value("readings", json::array())) {
      ++listed[reading.value("agentId", "") + ":" + reading.value("readingId", "")];
    }
    const uint64_t next = std::stoull(page.value("nextAfter", std::string("0")));
    if (next == after || page.value("readings", json::array()).empty()) break;
    after = next;
  }
  size_t listed_doubled = 0;
  for (const auto& [key, n] : listed) listed_doubled += n > 1;

  char line[320];
  std::snprintf(line, sizeof line, "  joins        %d in %.0f ms (join %s)\n", o.phones,
                join_wall_ms, Percentiles(join_ms).c_str());
  out << line;
  std::snprintf(line, sizeof line,
                "  readings     %d accepted in %.1f s: %.0f per second; POST %s\n", accepted,
                post_wall_ms / 1000.0, accepted / (post_wall_ms / 1000.0),
                Percentiles(post_ms).c_str());
  out << line;
  out << "               retries " << retries << ", answered as duplicates " << duplicates
      << ", refused " << refused << "\n";
  for (auto& phone : phones) {
    for (const std::string& why : phone->refused) out << "               refused: " << why << "\n";
  }
  size_t lost_events = 0, doubled_events = 0;
  std::vector<double> delivery;
  int reconnects = 0;
  for (auto& dash : dashboards) {
    for (const auto& [key, n] : listed) {
      if (!dash->seen.count(key)) ++lost_events;
    }
    for (const auto& [key, n] : dash->seen) doubled_events += n > 1;
    delivery.insert(delivery.end(), dash->delivery_ms.begin(), dash->delivery_ms.end());
    reconnects += dash->stream->reconnects();
  }
  std::snprintf(line, sizeof line,
                "  dashboards   %d × %zu reading events: lost %zu, doubled %zu, reconnects %d; "
                "post to event %s\n",
                o.dashboards, expected, lost_events, doubled_events, reconnects,
                Percentiles(delivery).c_str());
  out << line;
  size_t goals_missing = 0;
  if (o.planning) {
    std::vector<double> goal_ms;
    for (auto& phone : phones) {
      reconnects += phone->stream->reconnects();
      auto found = phone->goals.find(phone->last_reading);
      if (found == phone->goals.end()) {
        ++goals_missing;
        continue;
      }
      goal_ms.push_back(Ms(found->second - phone->last_sent));
    }
    std::snprintf(line, sizeof line,
                  "  goals        %zu of %d phones got the goal answering their last reading; "
                  "post to goal %s\n",
                  phones.size() - goals_missing, o.phones, Percentiles(goal_ms).c_str());
    out << line;
  }
  auto stored = store::SessionStore::Open(store, /*read_only=*/true);
  size_t stored_count = 0;
  if (stored.ok()) {
    auto rows = stored->Readings(session_id);
    if (rows.ok()) stored_count = rows->size();
  }
  std::snprintf(line, sizeof line, "  recorder     %zu stored; gateway journal pending %u%s\n",
                stored_count, pending,
                settled_ms >= 0 ? (", all settled " + std::to_string(static_cast<int>(settled_ms)) +
                                   " ms after the last post")
                                      .c_str()
                                : ", NOT settled within the timeout");
  out << line;
  std::snprintf(line, sizeof line,
                "  gateway      %.0f MB resident, %d threads; %.2f CPU s while the phones posted "
                "(%.2f ms per reading)\n",
                gateway_mb, gateway_threads, post_cpu_s,
                1000.0 * post_cpu_s / std::max(1, accepted));
  out << line << std::flush;

  if (o.planning) {
    kriging->Stop();
    planner->Stop();
  }
  gateway.Stop();
  recorder.Stop();

  const size_t posted = static_cast<size_t>(o.phones) * o.readings_per_phone;
  std::vector<std::string> problems;
  if (expected + refused != posted)
    problems.push_back(std::to_string(posted - expected - refused) + " posts unanswered");
  if (refused > 0) problems.push_back(std::to_string(refused) + " readings refused");
  if (listed.size() != expected || listed_doubled > 0)
    problems.push_back("the gateway lists " + std::to_string(listed.size()) + " readings, " +
                       std::to_string(listed_doubled) + " of them twice");
  if (lost_events > 0 || doubled_events > 0) problems.push_back("dashboard events lost or doubled");
  if (goals_missing > 0) problems.push_back(std::to_string(goals_missing) + " last goals missing");
  if (stored_count != expected)
    problems.push_back("the recorder stored " + std::to_string(stored_count) + " of " +
                       std::to_string(expected));
  if (!problems.empty()) {
    std::string all;
    for (const std::string& p : problems) all += (all.empty() ? "" : "; ") + p;
    return Status::DataLoss(all + " (logs in " + dir.string() + ")");
  }
  out << "  nothing lost or doubled\n";
  fs::remove_all(dir);
  return Status::Ok();
}

}  // namespace bionic::bench
