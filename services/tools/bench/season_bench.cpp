#include "bench/season_bench.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iomanip>

#include "core/clock.h"
#include "gateway/event_hub.h"
#include "gateway/gateway_store.h"
#include "gateway/registry.h"

namespace bionic::bench {
namespace {

namespace api = ::bionic::api::v1;
namespace fs = std::filesystem;
using gateway::Outbox;
using gateway::Registry;

constexpr int64_t kDay = 24LL * 3600 * 1000;

gateway::RegistryOptions Options() {
  gateway::RegistryOptions options;
  options.join_key = "0123456789abcdef0123456789abcdef";
  options.laptop_key = "bench";
  return options;
}

// One session of `readings` readings by one person, confirmed by the recorder; ended at
// `end_ms` unless it is 0.
Status AddSession(Registry& registry, int index, int readings, int64_t start_ms, int64_t end_ms) {
  api::CreateSessionRequest request;
  request.set_name("day " + std::to_string(index));
  request.mutable_grid()->set_origin_lat_deg(40.7643);
  request.mutable_grid()->set_origin_lon_deg(-74.1712);
  request.mutable_grid()->set_cell_size_m(5);
  request.mutable_grid()->set_width_cells(30);
  request.mutable_grid()->set_height_cells(30);
  Outbox out;
  auto created = registry.CreateSession(request, start_ms, &out);
  if (!created.ok()) return created.status();
  const std::string id = created->session().session_id();
  api::JoinRequest join;
  join.set_display_name("Ana");
  auto joined = registry.Join(id, join, start_ms);
  if (!joined.ok()) return joined.status();
  for (int i = 0; i < readings; ++i) {
    api::MeasurementRequest r;
    r.set_reading_id("r-" + std::to_string(i));
    r.set_taken_unix_ms(start_ms + i);
    r.mutable_fix()->set_lat_deg(40.76432 + 0.00004 * (i % 30));
    r.mutable_fix()->set_lon_deg(-74.17118 + 0.00005 * (i / 30));
    r.mutable_fix()->set_accuracy_m(3);
    r.set_value(0.2 + 0.001 * i);
    Outbox posted;
    auto answer = registry.PostMeasurement(id, joined->agent_id(), r, start_ms + i, &posted);
    if (!answer.ok()) return answer.status().WithContext("session " + id);
    for (const msg::Measurement& m : posted.readings) registry.OnReading(m, true);
  }
  registry.FlushAcknowledgments();
  if (end_ms == 0) return Status::Ok();
  return registry.EndSession(id, end_ms, &out).status();
}

}  // namespace

Status RunSeasonBench(const SeasonBenchOptions& options, std::ostream& out) {
  if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);
  if (options.readings < 0 || options.repeats < 1) {
    return Status::InvalidArgument("--readings must be ≥ 0 and --repeats ≥ 1");
  }
  out << "ended sessions  readings each  build (s)  restart median (ms)  republished "
         "configs/readings\n";
  std::vector<int> runs = {0};
  runs.insert(runs.end(), options.ended.begin(), options.ended.end());
  for (const int ended : runs) {
    const fs::path dir =
        fs::path(options.dir) / ("bionic-season-bench-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    auto store = gateway::GatewayStore::Open((dir / "gateway.sqlite").string());
    if (!store.ok()) return store.status();
    gateway::EventHub hub(1);
    // The season began months ago, one session a day; the one running session is today's.
    const int64_t now = NowUnixMs();
    const int64_t first = now - (static_cast<int64_t>(ended) + 30) * kDay;
    const auto built_from = std::chrono::steady_clock::now();
    {
      Outbox recovered;
      auto registry = Registry::Create(&*store, &hub, Options(), &recovered);
      if (!registry.ok()) return registry.status();
      for (int i = 0; i < ended; ++i) {
        const int64_t day = first + i * kDay;
        BIONIC_RETURN_IF_ERROR(AddSession(**registry, i, options.readings, day, day + kDay / 2));
      }
      BIONIC_RETURN_IF_ERROR(AddSession(**registry, ended, options.readings, now - 60000, 0));
    }
    const double build_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - built_from).count();
    std::vector<double> ms;
    Outbox recovered;
    for (int r = 0; r < options.repeats; ++r) {
      recovered = Outbox();
      const auto from = std::chrono::steady_clock::now();
      auto registry = Registry::Create(&*store, &hub, Options(), &recovered);
      if (!registry.ok()) return registry.status();
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - from)
              .count());
    }
    std::sort(ms.begin(), ms.end());
    out << std::setw(14) << ended << "  " << std::setw(13) << options.readings << "  "
        << std::setw(9) << std::fixed << std::setprecision(1) << build_s << "  " << std::setw(19)
        << std::setprecision(2) << ms[ms.size() / 2] << "  " << recovered.configs.size() << "/"
        << recovered.readings.size() << "\n";
    fs::remove_all(dir);
  }
  return Status::Ok();
}

}  // namespace bionic::bench
