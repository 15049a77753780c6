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

#include "bench/event_stream.h"
#include "core/clock.h"
#include "core/data_dir.h"
#include "core/geo.h"
#include "core/mutex.h"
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

struct Phone {
  std::string agent_id, token;
  std::vector<double> post_ms;  // accepted posts
  int accepted = 0, duplicates = 0, retries = 0;
  std::vector<std::string> refused;  // 4xx answers
  std::string last_reading;
  Clock::time_point last_sent;
  Mutex mutex;
  // forReadingId → when it arrived; written by the stream thread
  std::map<std::string, Clock::time_point> goals GUARDED_BY(mutex);
  std::unique_ptr<EventStream> stream;
};

struct Dashboard {
  Mutex mutex;
  std::map<std::string, int> seen GUARDED_BY(mutex);  // "agent:reading" → times seen
  std::vector<double> delivery_ms GUARDED_BY(mutex);
  std::unique_ptr<EventStream> stream;
};

// One run, phase by phase: the system up, the session, the dashboards, the phones joining and
// posting, everything settling, then what the gateway lists, the report and the verdict.
class GatewayBenchRun {
 public:
  explicit GatewayBenchRun(const GatewayBenchOptions& o) : o_(o) {}
  ~GatewayBenchRun() { StopAll(); }

  Status StartSystem();
  Status CreateSession();
  void OpenDashboards();
  Status JoinPhones();
  Status OpenPhoneStreams();
  void PostReadings();
  void WaitForSettling();
  Status ListReadings();
  void Report(std::ostream& out);
  // Stops the processes; DataLoss naming what was lost or doubled, else Ok (and the logs go).
  Status Verdict();

 private:
  Status Failed(const std::string& what) const {
    return Status::Unavailable(what + " (logs in " + dir_.string() + ")");
  }
  void PostAll(Phone& phone, size_t index, const LocalFrame& frame);
  void StopAll();

  const GatewayBenchOptions o_;
  fs::path dir_;
  std::string store_;
  std::unique_ptr<Subprocess> recorder_, kriging_, planner_, gateway_;
  int http_port_ = 0, phone_port_ = 0;
  std::unique_ptr<httplib::Client> admin_;
  std::string session_id_, join_token_, base_;

  Mutex sent_mutex_;
  // "agent:reading" → when its post began
  std::map<std::string, Clock::time_point> sent_ GUARDED_BY(sent_mutex_);
  std::vector<std::unique_ptr<Dashboard>> dashboards_;
  std::vector<std::unique_ptr<Phone>> phones_;

  // Measured.
  std::vector<double> join_ms_;
  double join_wall_ms_ = 0, post_wall_ms_ = 0, post_cpu_s_ = 0, settled_ms_ = -1;
  int accepted_ = 0, duplicates_ = 0, retries_ = 0, refused_ = 0;
  std::vector<double> post_ms_;
  uint32_t pending_ = 0;
  double gateway_mb_ = 0;
  int gateway_threads_ = 0;
  std::map<std::string, int> listed_;  // what the gateway lists: "agent:reading" → times
  size_t lost_events_ = 0, doubled_events_ = 0, goals_missing_ = 0, stored_count_ = 0;
};

Status GatewayBenchRun::StartSystem() {
  const std::string exe = o_.executable.empty() ? SelfExecutable() : o_.executable;
  dir_ = fs::temp_directory_path() / ("bionic_gateway_bench_" + std::to_string(getpid()));
  fs::remove_all(dir_);
  fs::create_directories(dir_);
  const int domain = o_.domain_id >= 0 ? o_.domain_id : 170 + static_cast<int>(getpid() % 8);
  const std::vector<std::string> env = {"BIONIC_DOMAIN_ID=" + std::to_string(domain),
                                        "BIONIC_DDS_LOCALHOST=1", "BIONIC_LOG_LEVEL=warning"};
  const auto start = [&](std::vector<std::string> args, const std::string& log) {
    args.insert(args.begin(), exe);
    return std::make_unique<Subprocess>(args, env, (dir_ / log).string());
  };
  store_ = (dir_ / "store.sqlite").string();
  recorder_ = start({"recorder", "--store", store_}, "recorder.log");
  if (o_.planning) {
    kriging_ = start({"kriging"}, "kriging.log");
    planner_ = start({"planner"}, "planner.log");
  }
  // No rate limit worth the name: the phones here post as fast as they are answered.
  std::vector<std::string> gateway_args = {"gateway",
                                           "--bind",
                                           "127.0.0.1",
                                           "--https-port",
                                           "0",
                                           "--http-port",
                                           "0",
                                           "--data-dir",
                                           (dir_ / "gateway").string(),
                                           "--rate",
                                           "100000"};
  if (!o_.https) gateway_args.push_back("--no-https");
  gateway_ = start(gateway_args, "gateway.log");

  int https_port = 0;
  for (const auto until = Clock::now() + std::chrono::seconds(30);
       !ReadPorts((dir_ / "gateway" / "listening.json").string(), gateway_->pid(), o_.https,
                  &http_port_, &https_port);) {
    if (Clock::now() > until || !gateway_->running()) return Failed("the gateway did not start");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  phone_port_ = o_.https ? https_port : http_port_;
  admin_ = MakeClient(false, http_port_);
  // The laptop's key, which the gateway wrote before it listened.
  std::string laptop_key;
  std::getline(std::ifstream(LaptopKeyPath((dir_ / "gateway").string())), laptop_key);
  admin_->set_default_headers({{"Authorization", "Bearer " + laptop_key}});
  // The services announce themselves on DDS; the gateway's health says when it heard them.
  for (const auto until = Clock::now() + std::chrono::seconds(60);;) {
    auto health = admin_->Get("/healthz");
    if (health && health->status == 200) {
      const json h = json::parse(health->body);
      bool ready = true;
      for (const auto& problem : h.value("problems", json::array())) {
        const std::string p = problem;
        ready = ready && !(p.find("recorder") != std::string::npos ||
                           (o_.planning && (p.find("kriging") != std::string::npos ||
                                            p.find("planner") != std::string::npos)));
      }
      if (ready) return Status::Ok();
    }
    if (Clock::now() > until) return Failed("the services did not come up");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

Status GatewayBenchRun::CreateSession() {
  const json create = {{"name", "gateway bench"},
                       {"grid",
                        {{"originLatDeg", kOriginLat},
                         {"originLonDeg", kOriginLon},
                         {"cellSizeM", o_.cell_size_m},
                         {"widthCells", o_.grid_cells},
                         {"heightCells", o_.grid_cells}}}};
  auto created = admin_->Post("/api/v1/sessions", create.dump(), "application/json");
  if (!created || created->status != 201) return Failed("creating the session failed");
  const json session = json::parse(created->body);
  session_id_ = session["session"]["sessionId"];
  join_token_ = session["joinToken"];
  base_ = "/api/v1/sessions/" + session_id_;
  return Status::Ok();
}

void GatewayBenchRun::OpenDashboards() {
  for (int d = 0; d < o_.dashboards; ++d) {
    auto dash = std::make_unique<Dashboard>();
    Dashboard* raw = dash.get();
    dash->stream = std::make_unique<EventStream>(
        false, http_port_, base_ + "/events?token=" + join_token_,
        [this, raw](const std::string& type, const std::string& data) {
          if (type != "reading") return;
          const auto now = Clock::now();
          const json r = json::parse(data);
          const std::string key = r.value("agentId", "") + ":" + r.value("readingId", "");
          double ms = -1;
          {
            MutexLock lock(&sent_mutex_);
            auto found = sent_.find(key);
            if (found != sent_.end()) ms = Ms(now - found->second);
          }
          MutexLock lock(&raw->mutex);
          if (++raw->seen[key] == 1 && ms >= 0) raw->delivery_ms.push_back(ms);
        });
    dashboards_.push_back(std::move(dash));
  }
}

// Every phone at once, as after the QR code goes round.
Status GatewayBenchRun::JoinPhones() {
  for (int p = 0; p < o_.phones; ++p) phones_.push_back(std::make_unique<Phone>());
  join_ms_.assign(phones_.size(), 0.0);
  std::atomic<int> join_failures{0};
  const auto join_start = Clock::now();
  std::vector<std::thread> joining;
  for (size_t p = 0; p < phones_.size(); ++p) {
    joining.emplace_back([&, p] {
      auto client = MakeClient(o_.https, phone_port_);
      const auto t0 = Clock::now();
      const json body = {{"displayName", "phone " + std::to_string(p + 1)}};
      auto r =
          client->Post(base_ + "/agents", Bearer(join_token_), body.dump(), "application/json");
      join_ms_[p] = Ms(Clock::now() - t0);
      if (!r || r->status != 201) {
        ++join_failures;
        return;
      }
      const json joined = json::parse(r->body);
      phones_[p]->agent_id = joined["agentId"];
      phones_[p]->token = joined["agentToken"];
    });
  }
  for (std::thread& t : joining) t.join();
  if (join_failures > 0) return Failed(std::to_string(join_failures.load()) + " joins failed");
  join_wall_ms_ = Ms(Clock::now() - join_start);
  return Status::Ok();
}

Status GatewayBenchRun::OpenPhoneStreams() {
  for (auto& phone : phones_) {
    Phone* raw = phone.get();
    phone->stream = std::make_unique<EventStream>(
        o_.https, phone_port_, base_ + "/events?token=" + phone->token,
        [raw](const std::string& type, const std::string& data) {
          if (type != "goal") return;
          const json g = json::parse(data);
          MutexLock lock(&raw->mutex);
          raw->goals.emplace(g.value("forReadingId", ""), Clock::now());
        });
  }
  for (const auto until = Clock::now() + std::chrono::seconds(30);;) {
    bool all = true;
    for (auto& phone : phones_) all = all && phone->stream->opened();
    for (auto& dash : dashboards_) all = all && dash->stream->opened();
    if (all) return Status::Ok();
    if (Clock::now() > until) return Failed("event streams did not open");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// Each phone over its own keep-alive connection, a position then its readings, each retried
// (same id, same bytes) on a transport error or a 5xx as the phone's outbox does.
void GatewayBenchRun::PostReadings() {
  const LocalFrame frame(kOriginLat, kOriginLon);
  const auto post_start = Clock::now();
  const double cpu_before = CpuSeconds(gateway_->pid());
  std::vector<std::thread> posting;
  for (size_t p = 0; p < phones_.size(); ++p) {
    posting.emplace_back([&, p] { PostAll(*phones_[p], p, frame); });
  }
  for (std::thread& t : posting) t.join();
  post_wall_ms_ = Ms(Clock::now() - post_start);
  post_cpu_s_ = CpuSeconds(gateway_->pid()) - cpu_before;
  for (auto& phone : phones_) {
    accepted_ += phone->accepted;
    duplicates_ += phone->duplicates;
    retries_ += phone->retries;
    refused_ += static_cast<int>(phone->refused.size());
    post_ms_.insert(post_ms_.end(), phone->post_ms.begin(), phone->post_ms.end());
  }
}

void GatewayBenchRun::PostAll(Phone& phone, size_t index, const LocalFrame& frame) {
  const double side_m = o_.grid_cells * o_.cell_size_m;
  Random random(Random::Derive(o_.seed, index));
  auto client = MakeClient(o_.https, phone_port_);
  const auto fix = [&] {
    // Inside the field, a cell's width from its edges.
    const LatLon at =
        frame.ToWgs84(o_.cell_size_m + random.Uniform() * (side_m - 2 * o_.cell_size_m),
                      o_.cell_size_m + random.Uniform() * (side_m - 2 * o_.cell_size_m));
    return json{{"latDeg", at.lat_deg}, {"lonDeg", at.lon_deg}, {"accuracyM", 3.0}};
  };
  const json state = {{"fix", fix()}, {"stampUnixMs", std::to_string(NowUnixMs())}};
  client->Post(base_ + "/agents/" + phone.agent_id + "/state", Bearer(phone.token), state.dump(),
               "application/json");
  for (int k = 1; k <= o_.readings_per_phone; ++k) {
    // Built piecewise: GCC 12 warns falsely (-Wrestrict) on "p" + std::to_string(…).
    std::string reading_id = std::to_string(index + 1);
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
      MutexLock lock(&sent_mutex_);
      sent_[phone.agent_id + ":" + reading_id] = t0;
    }
    for (int attempt = 0;; ++attempt) {
      auto r = client->Post(base_ + "/measurements", Bearer(phone.token), text, "application/json");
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
}

// Everything that follows from the posts: events, goals, the recorder's acknowledgments.
void GatewayBenchRun::WaitForSettling() {
  const size_t expected = static_cast<size_t>(accepted_);
  const auto settle_start = Clock::now();
  const auto deadline =
      settle_start + std::chrono::milliseconds(static_cast<int>(o_.timeout_s * 1000));
  for (;;) {
    bool done = true;
    for (auto& dash : dashboards_) {
      MutexLock lock(&dash->mutex);
      done = done && dash->seen.size() >= expected;
    }
    if (o_.planning) {
      for (auto& phone : phones_) {
        MutexLock lock(&phone->mutex);
        done = done && (phone->last_reading.empty() || phone->goals.count(phone->last_reading));
      }
    }
    auto health = admin_->Get("/healthz");
    pending_ = health && health->status == 200
                   ? json::parse(health->body).value("journalPending", 0u)
                   : 1u;
    done = done && pending_ == 0;
    if (done) {
      settled_ms_ = Ms(Clock::now() - settle_start);
      break;
    }
    if (Clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  gateway_mb_ = ResidentMb(gateway_->pid());
  gateway_threads_ = Threads(gateway_->pid());
  for (auto& phone : phones_) phone->stream->Stop();
  for (auto& dash : dashboards_) dash->stream->Stop();
}

// What the gateway lists, paged as the dashboard pages it; and what the recorder stored.
Status GatewayBenchRun::ListReadings() {
  for (uint64_t after = 0;;) {
    auto r = admin_->Get(base_ + "/readings?after=" + std::to_string(after) + "&limit=1000");
    if (!r || r->status != 200) return Failed("listing the readings failed");
    const json page = json::parse(r->body);
    for (const auto& reading : page.value("readings", json::array())) {
      ++listed_[reading.value("agentId", "") + ":" + reading.value("readingId", "")];
    }
    const uint64_t next = std::stoull(page.value("nextAfter", std::string("0")));
    if (next == after || page.value("readings", json::array()).empty()) break;
    after = next;
  }
  auto stored = store::SessionStore::Open(store_, /*read_only=*/true);
  if (stored.ok()) {
    auto rows = stored->Readings(session_id_);
    if (rows.ok()) stored_count_ = rows->size();
  }
  return Status::Ok();
}

void GatewayBenchRun::Report(std::ostream& out) {
  char line[320];
  std::snprintf(line, sizeof line, "  joins        %d in %.0f ms (join %s)\n", o_.phones,
                join_wall_ms_, Percentiles(join_ms_).c_str());
  out << line;
  std::snprintf(line, sizeof line,
                "  readings     %d accepted in %.1f s: %.0f per second; POST %s\n", accepted_,
                post_wall_ms_ / 1000.0, accepted_ / (post_wall_ms_ / 1000.0),
                Percentiles(post_ms_).c_str());
  out << line;
  out << "               retries " << retries_ << ", answered as duplicates " << duplicates_
      << ", refused " << refused_ << "\n";
  for (auto& phone : phones_) {
    for (const std::string& why : phone->refused) out << "               refused: " << why << "\n";
  }
  std::vector<double> delivery;
  int reconnects = 0;
  for (auto& dash : dashboards_) {
    MutexLock lock(&dash->mutex);
    for (const auto& [key, n] : listed_) {
      if (!dash->seen.count(key)) ++lost_events_;
    }
    for (const auto& [key, n] : dash->seen) doubled_events_ += n > 1;
    delivery.insert(delivery.end(), dash->delivery_ms.begin(), dash->delivery_ms.end());
    reconnects += dash->stream->reconnects();
  }
  std::snprintf(line, sizeof line,
                "  dashboards   %d × %d reading events: lost %zu, doubled %zu, reconnects %d; "
                "post to event %s\n",
                o_.dashboards, accepted_, lost_events_, doubled_events_, reconnects,
                Percentiles(delivery).c_str());
  out << line;
  if (o_.planning) {
    std::vector<double> goal_ms;
    for (auto& phone : phones_) {
      MutexLock lock(&phone->mutex);
      auto found = phone->goals.find(phone->last_reading);
      if (found == phone->goals.end()) {
        ++goals_missing_;
        continue;
      }
      goal_ms.push_back(Ms(found->second - phone->last_sent));
    }
    std::snprintf(line, sizeof line,
                  "  goals        %zu of %d phones got the goal answering their last reading; "
                  "post to goal %s\n",
                  phones_.size() - goals_missing_, o_.phones, Percentiles(goal_ms).c_str());
    out << line;
  }
  std::snprintf(line, sizeof line, "  recorder     %zu stored; gateway journal pending %u%s\n",
                stored_count_, pending_,
                settled_ms_ >= 0
                    ? (", all settled " + std::to_string(static_cast<int>(settled_ms_)) +
                       " ms after the last post")
                          .c_str()
                    : ", NOT settled within the timeout");
  out << line;
  std::snprintf(line, sizeof line,
                "  gateway      %.0f MB resident, %d threads; %.2f CPU s while the phones posted "
                "(%.2f ms per reading)\n",
                gateway_mb_, gateway_threads_, post_cpu_s_,
                1000.0 * post_cpu_s_ / std::max(1, accepted_));
  out << line << std::flush;
}

void GatewayBenchRun::StopAll() {
  for (auto* process : {&kriging_, &planner_, &gateway_, &recorder_}) {
    if (*process) (*process)->Stop();
  }
}

Status GatewayBenchRun::Verdict() {
  StopAll();
  const size_t expected = static_cast<size_t>(accepted_);
  const size_t posted = static_cast<size_t>(o_.phones) * o_.readings_per_phone;
  size_t listed_doubled = 0;
  for (const auto& [key, n] : listed_) listed_doubled += n > 1;
  std::vector<std::string> problems;
  if (expected + refused_ != posted)
    problems.push_back(std::to_string(posted - expected - refused_) + " posts unanswered");
  if (refused_ > 0) problems.push_back(std::to_string(refused_) + " readings refused");
  if (listed_.size() != expected || listed_doubled > 0)
    problems.push_back("the gateway lists " + std::to_string(listed_.size()) + " readings, " +
                       std::to_string(listed_doubled) + " of them twice");
  if (lost_events_ > 0 || doubled_events_ > 0)
    problems.push_back("dashboard events lost or doubled");
  if (goals_missing_ > 0)
    problems.push_back(std::to_string(goals_missing_) + " last goals missing");
  if (stored_count_ != expected)
    problems.push_back("the recorder stored " + std::to_string(stored_count_) + " of " +
                       std::to_string(expected));
  if (!problems.empty()) {
    std::string all;
    for (const std::string& p : problems) all += (all.empty() ? "" : "; ") + p;
    return Status::DataLoss(all + " (logs in " + dir_.string() + ")");
  }
  fs::remove_all(dir_);
  return Status::Ok();
}

}  // namespace

Status RunGatewayBench(const GatewayBenchOptions& o, std::ostream& out) {
  if (std::string error; !o.IsValid(&error)) return Status::InvalidArgument(error);
  if (o.phones < 1 || o.readings_per_phone < 1 || o.dashboards < 0 || o.grid_cells < 2 ||
      !(o.cell_size_m > 0)) {
    return Status::InvalidArgument("phones and readings must be ≥ 1, the grid ≥ 2 cells");
  }
  // A connection that closes under a request shows up as a failed request, not as a SIGPIPE
  // (OpenSSL writes with plain write()).
  std::signal(SIGPIPE, SIG_IGN);
  GatewayBenchRun run(o);
  BIONIC_RETURN_IF_ERROR(run.StartSystem());
  BIONIC_RETURN_IF_ERROR(run.CreateSession());
  run.OpenDashboards();
  out << "gateway under load: " << o.phones << " phones over " << (o.https ? "HTTPS" : "HTTP")
      << " (each with its event stream), " << o.dashboards << " dashboards, "
      << o.readings_per_phone << " readings per phone; recorder"
      << (o.planning ? ", kriging, planner" : "") << "; " << o.grid_cells << "×" << o.grid_cells
      << " cells of " << o.cell_size_m << " m\n"
      << std::flush;
  BIONIC_RETURN_IF_ERROR(run.JoinPhones());
  BIONIC_RETURN_IF_ERROR(run.OpenPhoneStreams());
  run.PostReadings();
  run.WaitForSettling();
  BIONIC_RETURN_IF_ERROR(run.ListReadings());
  run.Report(out);
  BIONIC_RETURN_IF_ERROR(run.Verdict());
  out << "  nothing lost or doubled\n";
  return Status::Ok();
}

}  // namespace bionic::bench
