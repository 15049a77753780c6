#include "kriging/kriging_sessions.h"

#include <algorithm>
#include <cmath>

#include "core/log.h"

namespace bionic::kriging {

namespace {

constexpr double kMiB = 1024.0 * 1024.0;

}  // namespace

bool KrigingSessionsOptions::IsValid(std::string* error) const {
  if (shards == 0 || shard >= shards) {
    *error = "KrigingSessionsOptions.shard must be in [0, shards) with shards ≥ 1";
    return false;
  }
  if (!(rebuild_tolerance >= 0.0)) {
    *error = "KrigingSessionsOptions.rebuild_tolerance must be ≥ 0";
    return false;
  }
  if (min_readings < 1) {
    *error = "KrigingSessionsOptions.min_readings must be at least 1";
    return false;
  }
  if (instance_id.empty()) {
    *error = "KrigingSessionsOptions.instance_id must not be empty";
    return false;
  }
  if (!(map_mb_per_s >= 0.0) || !std::isfinite(map_mb_per_s)) {
    *error = "KrigingSessionsOptions.map_mb_per_s must be finite and ≥ 0";
    return false;
  }
  if (!(patch_max_cell_fraction >= 0.0 && patch_max_cell_fraction <= 1.0)) {
    *error = "KrigingSessionsOptions.patch_max_cell_fraction must be in [0, 1]";
    return false;
  }
  if (full_map_every_ms < 0) {
    *error = "KrigingSessionsOptions.full_map_every_ms must be ≥ 0";
    return false;
  }
  return local.IsValid(error);
}

bool SameReading(const msg::Measurement& a, const msg::Measurement& b) {
  auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  return a.agent_id() == b.agent_id() && a.agent_seq() == b.agent_seq() &&
         a.taken_unix_ms() == b.taken_unix_ms() && same(a.value(), b.value()) &&
         same(a.position().east_m(), b.position().east_m()) &&
         same(a.position().north_m(), b.position().north_m());
}

KrigingSessions::KrigingSessions(const KrigingSessionsOptions& options) : options_(options) {}

bool KrigingSessions::Keeps(const std::string& session_id) const {
  return options_.assignment == Assignment::kRendezvous ||
         session::ShardOf(session_id, options_.shards) == options_.shard;
}

bool KrigingSessions::Serves(const std::string& session_id) const {
  if (options_.assignment == Assignment::kShard) return Keeps(session_id);
  auto found = sessions_.find(session_id);
  return found != sessions_.end() && found->second.served;
}

std::vector<std::string> KrigingSessions::sessions() const {
  std::vector<std::string> out;
  for (const auto& [id, s] : sessions_) {
    if (s.served) out.push_back(id);
  }
  return out;
}

std::vector<std::string> KrigingSessions::known_sessions() const {
  std::vector<std::string> out;
  for (const auto& [id, s] : sessions_) out.push_back(id);
  return out;
}

std::vector<KrigingSessions::Claim> KrigingSessions::Claims() const {
  std::vector<Claim> out;
  for (const auto& [id, s] : sessions_) out.push_back({id, s.served, s.version, s.known_count});
  return out;
}

std::vector<KrigingSessions::Load> KrigingSessions::Loads() const {
  std::vector<Load> out;
  for (const auto& [id, s] : sessions_) {
    if (!s.served) continue;
    Load load;
    load.session_id = id;
    load.readings = s.accepted.size();
    // The accepted samples and their index are the session's too, not only the engine's.
    load.memory_bytes =
        s.accepted.capacity() * sizeof(msg::Measurement) +
        s.by_id.size() * (sizeof(std::string) + sizeof(size_t) + 32) +
        (s.last_map.estimate().capacity() + s.last_map.variance().capacity()) * sizeof(double);
    // While an update runs the kriging is its own: the figures of the last one collected.
    if (s.kriging != nullptr && (s.worker == nullptr || s.worker->idle())) {
      load.locations = s.kriging->locations();
      load.neighbourhood_nmax = s.kriging->local() ? s.kriging->neighbourhood().nmax : 0;
      load.memory_bytes += s.kriging->MemoryBytes();
    } else {
      load.memory_bytes += s.memory_bytes;
    }
    out.push_back(load);
  }
  return out;
}

size_t KrigingSessions::accepted_readings(const std::string& session_id) const {
  auto found = sessions_.find(session_id);
  return found == sessions_.end() ? 0 : found->second.accepted.size();
}

uint64_t KrigingSessions::map_version(const std::string& session_id) const {
  auto found = sessions_.find(session_id);
  return found == sessions_.end() ? 0 : found->second.version;
}

bool KrigingSessions::has_work() const {
  for (const auto& [id, s] : sessions_) {
    if (!s.queued.empty() || s.map_due || (s.served && (s.dirty || !s.last_map_out))) return true;
  }
  return false;
}

void KrigingSessions::Settle(Session* s) {
  if (s->worker != nullptr) {
    s->worker->Wait();
    if (s->worker->finished()) s->worker->Collect();
  }
  s->map_due = false;
  s->errors.clear();
}

Status KrigingSessions::Rebuild(Session* s) {
  Settle(s);
  // The next map goes out whole: a new model, owner or grid changes most cells, and a new
  // owner's readers hold another's map.
  s->last_map = msg::MapEstimate();
  s->last_map_out = true;
  if (!s->served) {
    s->kriging.reset();
    s->queued.clear();
    s->dirty = false;
    return Status::Ok();
  }
  geostat::LiveKrigingOptions options;
  options.grid = s->spec.grid;
  options.fit.model = s->spec.variogram_model;
  options.kriging.threads = options_.threads;
  options.min_readings = options_.min_readings;
  options.rebuild_tolerance = options_.rebuild_tolerance;
  options.local = options_.local;
  auto kriging = geostat::LiveKriging::Create(options);
  if (!kriging.ok()) return kriging.status();
  s->kriging = std::move(kriging).value();
  // Every accepted reading is kriged again in the next Flush.
  s->queued.clear();
  for (size_t i = 0; i < s->accepted.size(); ++i) s->queued.push_back(i);
  s->dirty = !s->accepted.empty();
  return Status::Ok();
}

Status KrigingSessions::OnConfig(const msg::SessionConfig& config, int64_t now_ms) {
  if (!Keeps(config.session_id())) return Status::Ok();
  StatusOr<session::SessionSpec> spec = session::SpecFromConfig(config);
  if (!spec.ok()) {
    Count("rejected_config");
    return spec.status().WithContext("session " + config.session_id());
  }
  auto found = sessions_.find(spec->session_id);
  if (found != sessions_.end()) {
    Session& s = found->second;
    if (spec->revision < s.spec.revision) return Status::Ok();  // an older revision
    const bool geometry_changed = spec->grid.width != s.spec.grid.width ||
                                  spec->grid.height != s.spec.grid.height ||
                                  spec->grid.cell_size_m != s.spec.grid.cell_size_m ||
                                  spec->obstacles.blocked != s.spec.obstacles.blocked ||
                                  spec->variogram_model != s.spec.variogram_model;
    s.spec = *spec;
    if (!geometry_changed) return Status::Ok();
    s.grid_changed = s.served;
    return Rebuild(&s);
  }
  Session& s = sessions_[spec->session_id];
  s.spec = *spec;
  s.served = options_.assignment == Assignment::kShard;
  auto seen = seen_versions_.find(spec->session_id);
  if (seen != seen_versions_.end()) s.version = seen->second;
  auto seen_count = seen_counts_.find(spec->session_id);
  if (seen_count != seen_counts_.end()) s.known_count = seen_count->second;
  BIONIC_RETURN_IF_ERROR(Rebuild(&s));
  // Readings that arrived before their session did.
  auto pending = pending_.find(spec->session_id);
  if (pending != pending_.end()) {
    for (auto& [when, m] : pending->second.readings) {
      counters_["pending"] -= 1;
      session::Rejection rejection;
      OnMeasurement(m, now_ms, &rejection);
    }
    pending_.erase(pending);
  }
  return Status::Ok();
}

void KrigingSessions::OnMapSeen(const std::string& session_id, uint64_t version,
                                uint32_t measurement_count) {
  if (!Keeps(session_id)) return;
  uint64_t& seen = seen_versions_[session_id];
  seen = std::max(seen, version);
  uint32_t& seen_count = seen_counts_[session_id];
  seen_count = std::max(seen_count, measurement_count);
  auto found = sessions_.find(session_id);
  if (found == sessions_.end()) return;
  Session& s = found->second;
  if (s.served && s.published_version > 0 && version > s.published_version &&
      measurement_count < s.accepted.size()) {
    s.republish = s.dirty = true;
  }
  s.version = std::max(s.version, version);
  s.known_count = std::max(s.known_count, measurement_count);
}

bool KrigingSessions::Acquire(const std::string& session_id, uint64_t version_floor,
                              uint32_t count_floor) {
  auto found = sessions_.find(session_id);
  if (found == sessions_.end()) return false;
  Session& s = found->second;
  s.version = std::max(s.version, version_floor);
  s.known_count = std::max(s.known_count, count_floor);
  if (s.served) return true;
  if (s.version > 0) s.version += options_.takeover_version_gap;
  s.served = true;
  const Status rebuilt = Rebuild(&s);
  if (!rebuilt.ok()) {
    // The spec was valid when it arrived, so this is a kriging set-up failure: say so, and
    // stay the owner (another instance would fail alike).
    Count("kriging_errors");
    BIONIC_LOG(Error) << "session " << session_id << ": " << rebuilt.ToString();
  }
  Count("sessions_acquired");
  return true;
}

void KrigingSessions::Release(const std::string& session_id) {
  auto found = sessions_.find(session_id);
  if (found == sessions_.end() || !found->second.served) return;
  found->second.served = false;
  // Unserved, Rebuild only drops the model (the readings stay): it cannot fail.
  (void)Rebuild(&found->second);
  Count("sessions_released");
}

Outcome KrigingSessions::Accept(Session* s, const msg::Measurement& m,
                                session::Rejection* rejection) {
  auto existing = s->by_id.find(m.measurement_id());
  if (existing != s->by_id.end()) {
    if (SameReading(s->accepted[existing->second], m)) {
      Count("duplicate");
      return Outcome::kDuplicate;
    }
    Count("conflicting_duplicate");
    BIONIC_LOG(Warning) << "session " << m.session_id() << ": reading " << m.measurement_id()
                        << " arrived again with other content; the first one stands";
    return Outcome::kConflictingDuplicate;
  }
  int col, row;
  const session::Rejection r = session::CheckReading(s->spec, m, &col, &row);
  if (r != session::Rejection::kNone) {
    if (rejection) *rejection = r;
    Count(session::RejectionName(r));
    BIONIC_LOG(Warning) << "session " << m.session_id() << ": " << session::RejectionName(r)
                        << " reading " << m.measurement_id() << " from " << m.agent_id();
    return Outcome::kRejected;
  }
  s->by_id[m.measurement_id()] = s->accepted.size();
  auto [newest, first] = s->newest_of_agent.emplace(m.agent_id(), s->accepted.size());
  if (!first && s->accepted[newest->second].agent_seq() < m.agent_seq()) {
    newest->second = s->accepted.size();
  }
  s->accepted.push_back(m);
  if (s->served) {
    s->queued.push_back(s->accepted.size() - 1);
    s->dirty = true;
  }
  Count("accepted");
  return Outcome::kAccepted;
}

Outcome KrigingSessions::OnMeasurement(const msg::Measurement& m, int64_t now_ms,
                                       session::Rejection* rejection) {
  if (rejection) *rejection = session::Rejection::kNone;
  if (m.session_id().empty() || m.session_id().size() > session::kMaxIdLength) {
    if (rejection) *rejection = session::Rejection::kMalformed;
    Count("rejected_malformed");
    BIONIC_LOG(Warning) << "rejected a reading with an empty or overlong session id ('"
                        << m.session_id() << "', reading '" << m.measurement_id() << "')";
    return Outcome::kRejected;
  }
  if (!Keeps(m.session_id())) return Outcome::kNotServed;
  auto found = sessions_.find(m.session_id());
  if (found == sessions_.end()) {
    Pending& p = pending_[m.session_id()];
    if (p.readings.size() >= options_.max_pending_per_session) {
      Count("rejected_unknown_session");
      return Outcome::kRejected;
    }
    p.readings.emplace_back(now_ms, m);
    Count("pending");
    return Outcome::kPending;
  }
  return Accept(&found->second, m, rejection);
}

void KrigingSessions::Forget(const std::string& session_id) {
  sessions_.erase(session_id);
  seen_versions_.erase(session_id);
  seen_counts_.erase(session_id);
  auto pending = pending_.find(session_id);
  if (pending != pending_.end()) {
    counters_["pending"] -= pending->second.readings.size();
    pending_.erase(pending);
  }
}

void KrigingSessions::ExpirePending(int64_t now_ms) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    auto& readings = it->second.readings;
    const auto expired = [&](const std::pair<int64_t, msg::Measurement>& entry) {
      if (now_ms - entry.first <= options_.pending_timeout_ms) return false;
      Count("rejected_unknown_session");
      counters_["pending"] -= 1;
      BIONIC_LOG(Warning) << "dropping reading " << entry.second.measurement_id() << ": session "
                          << it->first << " is unknown";
      return true;
    };
    readings.erase(std::remove_if(readings.begin(), readings.end(), expired), readings.end());
    it = readings.empty() ? pending_.erase(it) : std::next(it);
  }
}

std::vector<std::string> KrigingSessions::KrigeBatch(geostat::LiveKriging* kriging,
                                                     const std::vector<geostat::Reading>& batch,
                                                     const std::vector<std::string>& ids) {
  std::vector<std::string> errors;
  // Together: one variogram fit and one pass over the cells they change, so a burst costs
  // about what one reading does.
  const size_t before = kriging->readings();
  auto update = kriging->AddAll(batch);
  if (update.ok()) return errors;
  // The engine kept the readings before the one it could not take; from that one on they join
  // one at a time, so that only a reading the engine refuses on its own is left out.
  for (size_t i = kriging->readings() - before; i < batch.size(); ++i) {
    if (auto one = kriging->Add(batch[i]); !one.ok()) {
      errors.push_back("kriging reading " + ids[i] + " failed: " + one.status().ToString());
    }
  }
  return errors;
}

void KrigingSessions::HandOver(Session& s, int64_t now_ms) {
  // A few readings make a short update; behind, half the backlog at a time, so that throughput
  // grows with the backlog while the maps keep coming.
  const size_t take =
      options_.background
          ? std::min(s.queued.size(), std::max(options_.max_batch_readings, s.queued.size() / 2))
          : s.queued.size();
  std::vector<geostat::Reading> batch;
  std::vector<std::string> ids;
  batch.reserve(take);
  for (size_t k = 0; k < take; ++k) {
    const msg::Measurement& m = s.accepted[s.queued[k]];
    batch.push_back({m.position().east_m(), m.position().north_m(), m.value()});
    ids.push_back(m.measurement_id());
  }
  s.queued.erase(s.queued.begin(), s.queued.begin() + static_cast<std::ptrdiff_t>(take));
  s.dirty = !s.queued.empty();
  // Readings are queued in arrival order, so the map counts the accepted ones up to the
  // last handed over, and names each agent's newest among them.
  s.handed = s.queued.empty() ? s.accepted.size() : s.queued.front();
  if (s.queued.empty()) {
    s.handed_newest = s.newest_of_agent;
  } else {
    // Some agent's newest reading may still wait: its newest among the handed ones.
    s.handed_newest.clear();
    for (size_t i = 0; i < s.handed; ++i) {
      const msg::Measurement& m = s.accepted[i];
      auto it = s.handed_newest.find(m.agent_id());
      if (it == s.handed_newest.end() || s.accepted[it->second].agent_seq() < m.agent_seq()) {
        s.handed_newest[m.agent_id()] = i;
      }
    }
  }
  s.map_due = true;
  s.handed_ms = now_ms;
  s.finish_seen = false;
  Session* session = &s;
  auto job = [session, batch = std::move(batch), ids = std::move(ids)] {
    session->errors = KrigeBatch(session->kriging.get(), batch, ids);
    session->update_memory_bytes = session->kriging->MemoryBytes();
  };
  if (options_.background) {
    if (s.worker == nullptr) s.worker = std::make_unique<SessionWorker>(wake_);
    s.worker->Start(std::move(job));
  } else {
    job();
  }
}

void KrigingSessions::CollectMap(const std::string& id, Session& s, int64_t now_ms,
                                 const std::function<bool(const std::string&)>& may_publish,
                                 std::vector<msg::MapEstimate>* maps,
                                 std::vector<msg::MapPatch>* patches) {
  if (!s.map_due) return;
  if (s.worker != nullptr) {
    if (!s.worker->finished()) return;
    NoteFinish(s, now_ms);
    // Held with its update uncollected, so that the next update waits too: it would change
    // the layers this map is made from.
    if (now_ms < s.next_map_ms) {
      held_until_ms_ = std::min(held_until_ms_.value_or(s.next_map_ms), s.next_map_ms);
      return;
    }
    s.worker->Collect();
  }
  s.map_due = false;
  s.memory_bytes = s.update_memory_bytes;
  for (const std::string& error : s.errors) {
    Count("kriging_errors");
    BIONIC_LOG(Error) << "session " << id << ": " << error;
  }
  s.errors.clear();
  if (may_publish && !may_publish(id)) {
    // Ownership moved while the update ran: no map, but the next owner's turn (ours again,
    // perhaps) must publish one.
    s.dirty = true;
    return;
  }
  // A map counting no more readings than one already out adds nothing (a restart or a
  // takeover that has nothing new yet), and one counting fewer would step back.
  if (s.handed <= s.known_count && !s.grid_changed && !s.republish) return;
  s.grid_changed = s.republish = false;
  s.known_count = static_cast<uint32_t>(s.handed);
  const double bytes = Send(s, MakeMap(&s, now_ms), now_ms, maps, patches);
  if (options_.background && options_.map_mb_per_s > 0.0) {
    s.next_map_ms =
        now_ms + static_cast<int64_t>(std::ceil(1000.0 * bytes / (options_.map_mb_per_s * kMiB)));
  }
}

void KrigingSessions::NoteFinish(Session& s, int64_t now_ms) {
  if (s.finish_seen) return;
  s.finish_seen = true;
  // Rises at once to a longer update and falls slowly after it: an update that takes longer
  // than expected delays its map by the difference, one that takes less only waits.
  const int64_t took = std::max<int64_t>(0, now_ms - s.handed_ms);
  s.update_ms = std::max(took, s.update_ms * 3 / 4);
}

std::vector<msg::MapEstimate> KrigingSessions::Flush(
    int64_t now_ms, const std::function<bool(const std::string&)>& may_publish,
    std::vector<msg::MapPatch>* patches) {
  std::vector<msg::MapEstimate> maps;
  held_until_ms_.reset();
  for (auto& [id, s] : sessions_) {
    if (!s.served) continue;
    // A finished update's map first, so that the next batch goes to the worker at once.
    CollectMap(id, s, now_ms, may_publish, &maps, patches);
    if (!may_publish || may_publish(id)) SendFullMap(s, now_ms, &maps);
    const bool idle = s.worker == nullptr || s.worker->idle();
    if (s.dirty && idle && (!may_publish || may_publish(id))) {
      // Paced: the update starts when it would end as its map may go out, and takes the
      // readings that arrive until then.
      const int64_t start_ms = s.next_map_ms - s.update_ms;
      if (options_.background && now_ms < start_ms) {
        held_until_ms_ = std::min(held_until_ms_.value_or(start_ms), start_ms);
        continue;
      }
      HandOver(s, now_ms);
      // Without workers the update has run: its map too.
      if (!options_.background) CollectMap(id, s, now_ms, may_publish, &maps, patches);
    }
  }
  return maps;
}

}  // namespace bionic::kriging
