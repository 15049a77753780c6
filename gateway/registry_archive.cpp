// The registry's sessions over a season: the list of all of them, archiving the ended ones
// (out of memory and DDS, still in the store), what a session (archived or not) shows and
// exports, and deleting an ended session.
#include <algorithm>

#include "core/log.h"
#include "gateway/registry.h"

namespace bionic::gateway {

Status Registry::Missing(const std::string& id) const {
  if (FindArchived(id) != nullptr) return SessionEnded();
  return Status::NotFound("no session '" + id + "'");
}

const ArchivedSession* Registry::FindArchived(const std::string& id) const {
  auto found = archived_.find(id);
  return found == archived_.end() ? nullptr : &found->second;
}

ArchivedSession Registry::ArchiveOf(const SessionRecord& s, const StoredCounts& counts) const {
  ArchivedSession a;
  a.id = s.id;
  a.join_hash = s.join_hash;
  a.view = SessionView(s, false);
  // The obstacle cells can be most of a big field: the list needs none of them.
  a.view.clear_obstacles();
  a.view.set_agents(counts.agents);
  a.view.set_readings(counts.readings);
  return a;
}

StatusOr<ArchivedSession> Registry::ArchiveOfStored(const StoredSession& stored, int64_t ended_ms,
                                                    const StoredCounts& counts) const {
  SessionRecord s;
  s.id = stored.session_id;
  s.join_stored = stored.join_token;
  s.join_token = JoinTokens::Derive(options_.join_key, s.id, s.join_stored);
  s.join_hash = TokenHash(s.join_token);
  s.created_ms = stored.created_unix_ms;
  s.ended_ms = ended_ms;
  BIONIC_RETURN_IF_ERROR(FromApiJson(stored.request_json, &s.request));
  if (stored.config) {
    auto spec = session::SpecFromConfig(*stored.config);
    if (spec.ok()) s.spec = *spec;
  }
  return ArchiveOf(s, counts);
}

std::set<std::string> Registry::ArchivedAtStart(
    const std::vector<std::pair<std::string, int64_t>>& ends) const {
  std::vector<std::pair<int64_t, std::string>> newest_first;
  for (const auto& [id, ended_ms] : ends) newest_first.emplace_back(ended_ms, id);
  std::sort(newest_first.rbegin(), newest_first.rend());
  std::set<std::string> archived;
  int resident = 0;
  for (const auto& [ended_ms, id] : newest_first) {
    const bool recent = started_ms_ - ended_ms <= options_.ended_resident_ms;
    if (recent && resident < options_.max_resident_ended) {
      ++resident;
    } else {
      archived.insert(id);
    }
  }
  return archived;
}

api::SessionList Registry::ListSessions() const {
  MutexLock lock(&mutex_);
  api::SessionList out;
  for (const auto& [id, s] : sessions_) *out.add_sessions() = SessionView(s, true);
  for (const auto& [id, a] : archived_) *out.add_sessions() = a.view;
  std::sort(out.mutable_sessions()->begin(), out.mutable_sessions()->end(),
            [](const api::Session& a, const api::Session& b) {
              return a.created_unix_ms() > b.created_unix_ms();
            });
  return out;
}

StatusOr<bool> Registry::IsActive(const std::string& id) const {
  auto ended = EndedAt(id);
  if (!ended.ok()) return ended.status();
  return *ended == 0;
}

size_t Registry::ActiveCount() const {
  size_t n = 0;
  for (const auto& [id, s] : sessions_) n += s.ended_ms == 0 ? 1 : 0;
  return n;
}

StatusOr<std::vector<msg::Measurement>> Registry::StoredReadings(const std::string& id) const {
  auto journal = store_->JournalOf(id);
  if (!journal.ok()) return journal.status();
  std::vector<msg::Measurement> readings;
  readings.reserve(journal->size());
  for (JournalEntry& entry : *journal) readings.push_back(std::move(entry.reading));
  return readings;
}

StatusOr<Registry::ExportInfo> Registry::ExportInfoOf(const std::string& id) const {
  MutexLock lock(&mutex_);
  const SessionRecord* s = Find(id);
  if (s == nullptr) {
    if (FindArchived(id) != nullptr) return StoredExportInfo(id);
    return Missing(id);
  }
  ExportInfo info;
  info.name = s->request.name();
  info.variable = s->request.variable();
  info.unit = s->request.unit();
  info.created_ms = s->created_ms;
  for (const auto& [aid, a] : s->agents) info.display_names[aid] = a.display_name;
  info.spec = s->spec;
  return info;
}

StatusOr<Registry::ExportInfo> Registry::StoredExportInfo(const std::string& id) const {
  auto stored = store_->Session(id);
  if (!stored.ok()) return stored.status();
  if (!stored->has_value()) return Status::NotFound("no session '" + id + "'");
  api::CreateSessionRequest request;
  BIONIC_RETURN_IF_ERROR(FromApiJson((*stored)->request_json, &request));
  ExportInfo info;
  info.name = request.name();
  info.variable = request.variable();
  info.unit = request.unit();
  info.created_ms = (*stored)->created_unix_ms;
  if ((*stored)->config) {
    auto spec = session::SpecFromConfig(*(*stored)->config);
    if (!spec.ok()) return spec.status().WithContext("stored session " + id);
    info.spec = *spec;
  }
  auto agents = store_->AgentsOf(id);
  if (!agents.ok()) return agents.status();
  for (const StoredAgent& a : *agents) info.display_names[a.agent_id] = a.display_name;
  return info;
}

void Registry::Retire(const std::string& id, Outbox* out) {
  SessionRecord& s = sessions_.at(id);
  RetiredSession retired{id, {}, {}};
  for (const msg::Measurement& m : s.readings)
    retired.measurement_ids.push_back(m.measurement_id());
  for (const auto& [aid, a] : s.agents) {
    retired.agent_ids.push_back(aid);
    agent_requests_.Forget(id + "/" + aid);
  }
  out->retired.push_back(std::move(retired));
  joins_.Forget(id);
  sessions_.erase(id);
}

void Registry::ArchiveEndedSessions(int64_t now_ms, Outbox* out) {
  MutexLock lock(&mutex_);
  ArchiveLocked(now_ms, out);
}

void Registry::ArchiveLocked(int64_t now_ms, Outbox* out) {
  std::vector<std::pair<int64_t, SessionRecord*>> ended;
  for (auto& [id, s] : sessions_) {
    if (s.ended_ms != 0) ended.emplace_back(s.ended_ms, &s);
  }
  std::sort(ended.begin(), ended.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  for (size_t i = 0; i < ended.size(); ++i) {
    SessionRecord& s = *ended[i].second;
    const bool kept = i < static_cast<size_t>(options_.max_resident_ended) &&
                      now_ms - s.ended_ms <= options_.ended_resident_ms;
    if (kept) continue;
    // Until the recorder has every reading, the gateway's writer is what it would get them
    // from: the session stays and is tried again at the next call.
    auto pending = store_->PendingCount(s.id);
    if (!pending.ok() || *pending > 0) continue;
    // The map leaves memory here, and the GeoTIFF export reads it from the store from then on:
    // stored at the end already, unless that write failed. Until it is stored, the session stays.
    if (s.map && !store_->PutFinalMap(*s.map).ok()) continue;
    archived_[s.id] = ArchiveOf(
        s, {static_cast<uint32_t>(s.readings.size()), static_cast<uint32_t>(s.agents.size())});
    BIONIC_LOG(Info) << "session " << s.id << " archived (" << s.readings.size() << " readings)";
    Retire(s.id, out);
  }
}

Status Registry::DeleteSession(const std::string& id, const std::string& confirm, Outbox* out) {
  MutexLock lock(&mutex_);
  SessionRecord* s = Find(id);
  if (s == nullptr && FindArchived(id) == nullptr)
    return Status::NotFound("no session '" + id + "'");
  if (confirm != id) {
    return Status::InvalidArgument("deleting a session is for good: send ?confirm=" + id +
                                   " to confirm it");
  }
  if (s != nullptr && s->ended_ms == 0) {
    return Status::FailedPrecondition("end the session before deleting it");
  }
  auto pending = store_->PendingCount(id);
  if (!pending.ok())
    return Status::Unavailable("cannot read the journal: " + pending.status().message());
  if (*pending > 0) {
    return Status::Unavailable(std::to_string(*pending) +
                               " of its readings have not reached the recorder yet; try again "
                               "once it runs");
  }
  const Status deleted = store_->DeleteSession(id);
  if (!deleted.ok()) return Status::Unavailable("cannot delete the session: " + deleted.message());
  if (s != nullptr) Retire(id, out);
  archived_.erase(id);
  BIONIC_LOG(Info) << "session " << id << " deleted";
  return Status::Ok();
}

}  // namespace bionic::gateway
