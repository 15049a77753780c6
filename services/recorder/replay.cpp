#include "recorder/replay.h"

#include <chrono>
#include <set>
#include <thread>

#include "core/clock.h"
#include "core/options_check.h"
#include "store/session_store.h"

namespace bionic::recorder {

Status RunReplay(dds::Participant& participant, const ReplayOptions& options,
                 const std::function<bool()>& stop, std::ostream& out) {
  if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);
  if (!(options.speed >= 0)) return Status::InvalidArgument("--speed must be ≥ 0");
  auto store = store::SessionStore::Open(options.store_path, /*read_only=*/true);
  if (!store.ok()) return store.status();
  auto config = store->Session(options.session_id);
  if (!config.ok()) return config.status();
  if (!config->has_value()) {
    return Status::NotFound("no session '" + options.session_id + "' in " + options.store_path);
  }
  auto rows = store->Readings(options.session_id);
  if (!rows.ok()) return rows.status();
  const std::string target = options.into_session.empty() ? options.session_id + "-replay-" +
                                                                std::to_string(NowUnixMs() / 1000)
                                                          : options.into_session;

  auto configs = participant.CreateWriter<msg::SessionConfig>();
  auto readings = participant.CreateWriter<msg::Measurement>();
  auto states = participant.CreateWriter<msg::AgentState>();
  for (const Status& s : {configs.status(), readings.status(), states.status()}) {
    BIONIC_RETURN_IF_ERROR(s);
  }
  if (!(*readings)->WaitForMatched(1, std::chrono::milliseconds(options.match_timeout_ms))) {
    return Status::Unavailable(
        "no reader of readings on this DDS domain: start the services "
        "(bionic up) first");
  }
  msg::SessionConfig copy = **config;
  copy.session_id(target);
  copy.revision(1);
  copy.active(true);
  copy.name("replay of " + options.session_id);
  copy.created_unix_ms(NowUnixMs());
  BIONIC_RETURN_IF_ERROR((*configs)->Write(copy));
  out << "replaying " << rows->size() << " readings of " << options.session_id << " into " << target
      << (options.speed > 0 ? " at " + std::to_string(options.speed) + "×" : " at once") << "\n";

  std::set<std::string> agents;
  int64_t previous_taken = rows->empty() ? 0 : rows->front().reading.taken_unix_ms();
  size_t sent = 0;
  for (const store::ReadingRow& row : *rows) {
    if (stop()) break;
    msg::Measurement m = row.reading;
    if (options.speed > 0) {
      const int64_t gap = std::max<int64_t>(0, m.taken_unix_ms() - previous_taken);
      const auto until = std::chrono::steady_clock::now() +
                         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double, std::milli>(gap / options.speed));
      while (!stop() && std::chrono::steady_clock::now() < until) {
        std::this_thread::sleep_until(
            std::min(until, std::chrono::steady_clock::now() + std::chrono::milliseconds(100)));
      }
    }
    previous_taken = m.taken_unix_ms();
    m.session_id(target);
    m.published_unix_ms(NowUnixMs());
    m.source("replay");
    if (agents.insert(m.agent_id()).second) {
      msg::AgentState state;
      state.session_id(target);
      state.agent_id(m.agent_id());
      state.stamp_unix_ms(NowUnixMs());
      state.display_name(m.agent_id());
      state.status(msg::AGENT_ACTIVE);
      state.fix(m.fix());
      state.position(m.position());
      state.source("replay");
      BIONIC_RETURN_IF_ERROR((*states)->Write(state));
    }
    BIONIC_RETURN_IF_ERROR((*readings)->Write(m));
    ++sent;
  }
  BIONIC_RETURN_IF_ERROR((*readings)->WaitForAcknowledgments(std::chrono::seconds(30)));
  out << "replayed " << sent << " readings from " << agents.size() << " agents into " << target
      << "\n";
  return Status::Ok();
}

bool ReplayOptions::IsValid(std::string* error) const {
  return OptionsCheck("ReplayOptions", error)
      .NonEmpty("store_path", store_path)
      .NonEmpty("session_id", session_id)
      .AtLeast("speed", speed, 0)
      .AtLeast("match_timeout_ms", match_timeout_ms, 0)
      .ok();
}

}  // namespace bionic::recorder
