// The registry's sessions and agents: loading them, who a token is, creating and ending
// sessions, joining, positions, revocation and the dashboard's "agents" events. Readings, maps,
// goals and health are in registry_readings.cpp; the season (the list, archiving, deleting) in
// registry_archive.cpp.
#include "gateway/registry.h"

#include <algorithm>
#include <chrono>

#include "core/log.h"
#include "gateway/display_name.h"
#include "gateway/session_rules.h"
#include "gateway/validation.h"

namespace bionic::gateway {

Registry::Registry(GatewayStore* store, EventHub* hub, const RegistryOptions& options)
    : store_(store),
      hub_(hub),
      options_(options),
      agent_requests_({options.rate_per_s, options.rate_burst}),
      joins_({options.join_rate_per_s, options.join_burst}),
      admin_hash_(options.admin_token.empty() ? "" : TokenHash(options.admin_token)),
      laptop_hash_(options.laptop_key.empty() ? "" : TokenHash(options.laptop_key)),
      started_ms_(0) {}

StatusOr<std::unique_ptr<Registry>> Registry::Create(GatewayStore* store, EventHub* hub,
                                                     const RegistryOptions& options,
                                                     Outbox* recovered) {
  if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);
  std::unique_ptr<Registry> registry(new Registry(store, hub, options));
  registry->started_ms_ = std::chrono::duration_cast<std::chrono::milliseconds>(
                              std::chrono::system_clock::now().time_since_epoch())
                              .count();
  {
    // Nobody else holds the registry yet; Load is written for the lock like every reader.
    MutexLock lock(&registry->mutex_);
    BIONIC_RETURN_IF_ERROR(registry->Load(recovered));
  }
  return registry;
}

// Sessions, agents and the journal from the gateway's store: a restarted gateway serves the
// same tokens and republishes, first, every reading the recorder has not confirmed, then the
// confirmed ones of active sessions (for a recorder whose store was restored from a backup).
// An ended session's confirmed readings are the recorder's to keep.
//
// Archived sessions (ended_resident_ms, max_resident_ended) get only their summary: a restart
// with a season of them reads no more than their rows and counts, and publishes none of them,
// bar readings the recorder never confirmed.
Status Registry::Load(Outbox* recovered) {
  auto sessions = store_->Sessions();
  if (!sessions.ok()) return sessions.status();
  auto ends = store_->SessionEnds();
  if (!ends.ok()) return ends.status();
  const std::set<std::string> archived = ArchivedAtStart(*ends);
  std::map<std::string, StoredCounts> counts;
  if (!archived.empty()) {
    auto counted = store_->CountsBySession();
    if (!counted.ok()) return counted.status();
    counts = std::move(counted).value();
  }
  std::map<std::string, int64_t> ended_at(ends->begin(), ends->end());
  for (const StoredSession& stored : *sessions) {
    if (archived.count(stored.session_id)) {
      auto a = ArchiveOfStored(stored, ended_at[stored.session_id], counts[stored.session_id]);
      if (!a.ok()) return a.status();
      archived_[stored.session_id] = std::move(a).value();
      continue;
    }
    SessionRecord& s = sessions_[stored.session_id];
    s.id = stored.session_id;
    s.join_stored = stored.join_token;
    s.join_token = JoinTokens::Derive(options_.join_key, s.id, s.join_stored);
    s.join_hash = TokenHash(s.join_token);
    s.created_ms = stored.created_unix_ms;
    BIONIC_RETURN_IF_ERROR(FromApiJson(stored.request_json, &s.request));
    if (stored.config) {
      auto spec = session::SpecFromConfig(*stored.config);
      if (!spec.ok()) return spec.status().WithContext("stored session " + s.id);
      s.spec = *spec;
      s.config = *stored.config;
      recovered->configs.push_back(s.config);
    }
  }
  auto agents = store_->Agents();
  if (!agents.ok()) return agents.status();
  for (const StoredAgent& stored : *agents) {
    SessionRecord* s = Find(stored.session_id);
    if (s == nullptr) continue;
    AgentRecord& a = s->agents[stored.agent_id];
    a.agent_id = stored.agent_id;
    a.display_name = stored.display_name;
    a.joined_ms = stored.joined_unix_ms;
    const StoredAgentToken token = StoredAgentToken::Parse(stored.token);
    a.revoked = a.left = token.kind == StoredAgentToken::Kind::kRevoked;
    a.token_hash = token.hash;
    if (token.kind == StoredAgentToken::Kind::kLegacy) {
      // Stored before tokens were hashed: keep only the hash from now on.
      const Status rewritten =
          store_->SetAgentToken(s->id, a.agent_id, StoredAgentToken::OfHash(a.token_hash));
      if (!rewritten.ok()) return rewritten.WithContext("hashing stored agent tokens");
    }
    if (!a.revoked) s->agent_of_token[a.token_hash] = a.agent_id;
  }
  for (const auto& [id, ended_ms] : *ends) {
    if (SessionRecord* s = Find(id)) s->ended_ms = ended_ms;
  }
  // The resident sessions' readings, then what the recorder lacks of the archived ones.
  std::vector<JournalEntry> journal;
  for (const auto& [id, s] : sessions_) {
    auto entries = store_->JournalOf(id);
    if (!entries.ok()) return entries.status();
    for (JournalEntry& e : *entries) journal.push_back(std::move(e));
  }
  if (!archived.empty()) {
    auto unconfirmed = store_->UnconfirmedJournal();
    if (!unconfirmed.ok()) return unconfirmed.status();
    for (JournalEntry& e : *unconfirmed) {
      if (archived.count(e.reading.session_id())) journal.push_back(std::move(e));
    }
  }
  std::vector<msg::Measurement> confirmed;
  for (const JournalEntry& entry : journal) {
    const msg::Measurement& m = entry.reading;
    SessionRecord* s = Find(m.session_id());
    if (s == nullptr) {
      // An archived session's reading the recorder never confirmed: it still goes to it.
      if (!entry.acknowledged && archived.count(m.session_id())) recovered->readings.push_back(m);
      continue;
    }
    auto agent = s->agents.find(m.agent_id());
    if (agent != s->agents.end()) {
      // "Last seen" and the position survive a restart: the newest reading is the best record
      // of them the gateway kept (positions between readings are not written to disk).
      AgentRecord& a = agent->second;
      if (m.published_unix_ms() > a.last_seen_ms) {
        a.last_seen_ms = m.published_unix_ms();
        a.fix.set_lat_deg(m.fix().lat_deg());
        a.fix.set_lon_deg(m.fix().lon_deg());
        a.fix.set_accuracy_m(m.fix().accuracy_m());
        a.has_fix = true;
      }
    }
    s->admission.Restore(m.measurement_id(), m.agent_id(), entry.content_hash, m.agent_seq());
    s->reading_index[m.measurement_id()] = s->readings.size();
    s->readings.push_back(m);
    if (!entry.acknowledged) {
      recovered->readings.push_back(m);
    } else if (s->ended_ms == 0) {
      confirmed.push_back(m);
    }
  }
  recovered->readings.insert(recovered->readings.end(), confirmed.begin(), confirmed.end());
  return Status::Ok();
}

SessionRecord* Registry::Find(const std::string& id) {
  auto found = sessions_.find(id);
  return found == sessions_.end() ? nullptr : &found->second;
}

const SessionRecord* Registry::Find(const std::string& id) const {
  auto found = sessions_.find(id);
  return found == sessions_.end() ? nullptr : &found->second;
}

Status Registry::FindAgent(const std::string& id, const std::string& agent_id,
                           SessionRecord** session, AgentRecord** agent) {
  *session = Find(id);
  if (*session == nullptr) return Missing(id);
  auto found = (*session)->agents.find(agent_id);
  if (found == (*session)->agents.end()) return Status::NotFound("no agent '" + agent_id + "'");
  *agent = &found->second;
  return Status::Ok();
}

StatusOr<Caller> Registry::Authorize(const std::string& session_id, const std::string& token,
                                     bool loopback) const {
  MutexLock lock(&mutex_);
  // Only the admin learns that a session does not exist; anyone else is answered as for one
  // that does (a missing or unknown token: 401), so that ids cannot be probed.
  const bool unknown =
      !session_id.empty() && Find(session_id) == nullptr && FindArchived(session_id) == nullptr;
  const auto admin = [&]() -> StatusOr<Caller> {
    if (unknown) return Status::NotFound("no session '" + session_id + "'");
    return Caller{Role::kAdmin, ""};
  };
  if (!session_id.empty() && !unknown && Find(session_id) == nullptr) {
    const ArchivedSession* archived = FindArchived(session_id);
    // Only the admin and the join token (exports) reach an archived session; its agents'
    // tokens are no longer held, and all they could do is refused for an ended session.
    const std::string hash = token.empty() ? "" : TokenHash(token);
    if (!hash.empty() && ConstantTimeEquals(hash, archived->join_hash)) {
      return Caller{Role::kJoin, ""};
    }
    if ((!admin_hash_.empty() && ConstantTimeEquals(hash, admin_hash_)) ||
        (loopback && !laptop_hash_.empty() && ConstantTimeEquals(hash, laptop_hash_))) {
      return Caller{Role::kAdmin, ""};
    }
    return SessionEnded();
  }
  // A session's own token says who is calling, from the laptop too (phones tested on loopback
  // are still agents); without one, the laptop is the admin.
  // Tokens are compared as hashes: the store keeps no agent token, and a lookup by hash tells
  // an attacker nothing about how close a guess was.
  const std::string hash = token.empty() ? "" : TokenHash(token);
  if (!session_id.empty() && !unknown && !token.empty()) {
    const SessionRecord& s = *Find(session_id);
    if (ConstantTimeEquals(hash, s.join_hash)) return Caller{Role::kJoin, ""};
    auto agent = s.agent_of_token.find(hash);
    if (agent != s.agent_of_token.end()) return Caller{Role::kAgent, agent->second};
  }
  if (!admin_hash_.empty() && ConstantTimeEquals(hash, admin_hash_)) return admin();
  // The laptop key is good only where the laptop's own pages and tools call from.
  if (loopback && !laptop_hash_.empty() && ConstantTimeEquals(hash, laptop_hash_)) {
    return admin();
  }
  for (const auto& [id, other] : sessions_) {
    if (!token.empty() &&
        (ConstantTimeEquals(hash, other.join_hash) || other.agent_of_token.count(hash))) {
      return Status::PermissionDenied("this token belongs to another session");
    }
  }
  // A token that was sent but is unknown is refused even from the laptop.
  if (!token.empty()) {
    // The pages recognise the refusal by its first words; the rest says what to do.
    return Status::Unauthenticated(
        loopback ? "unknown token: not this gateway's laptop key (each start of `bionic up` "
                   "makes a new one): open the dashboard link it printed last"
                 : "unknown token: the laptop does not know this link (it is from an older "
                   "session, or the laptop's data was reset): scan the session's QR code again");
  }
  // Any process of any user on the laptop, and any page in its browser, can reach loopback:
  // being there is not enough.
  if (loopback) {
    return Status::Unauthenticated(
        "the laptop's listener needs the laptop key: open the dashboard link that `bionic up` "
        "printed, or send Authorization: Bearer with the key in the gateway's laptop.key");
  }
  return Status::Unauthenticated("a token is required (Authorization: Bearer or ?token=)");
}

StatusOr<api::CreateSessionResponse> Registry::CreateSession(
    const api::CreateSessionRequest& request, int64_t now_ms, Outbox* out) {
  auto checked = CheckSessionRequest(request, {options_.max_grid_cells});
  if (!checked.ok()) return checked.status();
  const api::CreateSessionRequest& r = checked->request;
  MutexLock lock(&mutex_);
  BIONIC_RETURN_IF_ERROR(
      BelowBound(ActiveCount(), options_.max_sessions, &Status::ResourceExhausted,
                 "the gateway runs the most sessions it can at once; end one to start another"));
  BIONIC_RETURN_IF_ERROR(AdmitKriging(r));
  std::string id;
  do {
    id = "s-" + RandomToken(3);
  } while (sessions_.count(id) || archived_.count(id));
  SessionRecord& s = sessions_[id];
  s.id = id;
  s.join_stored = JoinTokens::NewStored();
  s.join_token = JoinTokens::Derive(options_.join_key, id, s.join_stored);
  s.join_hash = TokenHash(s.join_token);
  s.created_ms = now_ms;
  s.request = r;
  if (s.request.name().empty()) s.request.set_name("Session " + id);
  StoredSession stored{id, s.join_stored, now_ms, ToApiJson(s.request), std::nullopt};
  if (checked->fixed_grid) {
    auto config = MakeGridConfig(id, s.created_ms, s.request, r.grid().origin_lat_deg(),
                                 r.grid().origin_lon_deg(), /*centred=*/false);
    if (!config.ok()) {
      sessions_.erase(id);
      return config.status();
    }
    stored.config = *config;
  }
  const Status persisted = store_->PutSession(stored);
  if (!persisted.ok()) {
    sessions_.erase(id);
    return Status::Unavailable("cannot store the session: " + persisted.message());
  }
  if (stored.config) CommitGrid(&s, *stored.config, out);
  BIONIC_LOG(Info) << "session " << id << " created (" << s.request.name() << ")";
  api::CreateSessionResponse response;
  *response.mutable_session() = SessionView(s, true);
  response.set_join_url(JoinUrlOf(options_.public_base_url, id, s.join_token));
  response.set_join_token(s.join_token);
  return response;
}

void Registry::CommitGrid(SessionRecord* s, const msg::SessionConfig& config, Outbox* out) {
  s->spec = *session::SpecFromConfig(config);  // MakeGridConfig checked it
  s->config = config;
  out->configs.push_back(config);
  PublishEvent(s->id, "session", "", false, SessionView(*s, false));
}

Status Registry::DefineCentredGrid(SessionRecord* s, double lat_deg, double lon_deg, Outbox* out) {
  auto config = MakeGridConfig(s->id, s->created_ms, s->request, lat_deg, lon_deg,
                               /*centred=*/true);
  if (!config.ok()) return config.status();
  const Status persisted =
      store_->PutSession({s->id, s->join_stored, s->created_ms, ToApiJson(s->request), *config});
  if (!persisted.ok()) {
    return Status::Unavailable("cannot store the session's grid (" + persisted.message() +
                               "); send the fix again");
  }
  CommitGrid(s, *config, out);
  return Status::Ok();
}

size_t Registry::AgentCount() const {
  size_t n = 0;
  for (const auto& [id, s] : sessions_) n += s.agents.size();
  return n;
}

size_t Registry::ReadingCount() const {
  size_t n = 0;
  for (const auto& [id, s] : sessions_) n += s.admission.journaled();
  return n;
}

api::Session Registry::SessionView(const SessionRecord& s, bool admin) const {
  api::Session v = gateway::SessionView(s, admin, options_.public_base_url);
  v.set_readings_max(static_cast<uint32_t>(options_.max_readings_per_session));
  return v;
}

api::AgentList Registry::AgentList(const SessionRecord& s, int64_t now_ms) const {
  return AgentListView(s, now_ms, options_.agent_active_ms);
}

StatusOr<api::Session> Registry::GetSession(const std::string& id, bool admin) const {
  MutexLock lock(&mutex_);
  const SessionRecord* s = Find(id);
  if (s == nullptr) {
    if (const ArchivedSession* archived = FindArchived(id)) return archived->view;
    return Missing(id);
  }
  return SessionView(*s, admin);
}

StatusOr<std::string> Registry::JoinUrl(const std::string& id) const {
  MutexLock lock(&mutex_);
  const SessionRecord* s = Find(id);
  if (s == nullptr) return Missing(id);
  return JoinUrlOf(options_.public_base_url, id, s->join_token);
}

StatusOr<api::Session> Registry::EndSession(const std::string& id, int64_t now_ms, Outbox* out) {
  MutexLock lock(&mutex_);
  SessionRecord* s = Find(id);
  if (s == nullptr) {
    if (const ArchivedSession* archived = FindArchived(id)) return archived->view;
    return Missing(id);
  }
  if (s->ended_ms != 0) return SessionView(*s, true);
  const Status stored = store_->PutSessionEnd(id, now_ms);
  if (!stored.ok()) return Status::Unavailable("cannot store the end: " + stored.message());
  s->ended_ms = now_ms;
  if (s->spec) {
    s->spec->active = false;
    s->spec->revision += 1;
    s->config.active(false);
    s->config.revision(s->spec->revision);
    const Status persisted = store_->PutSession(
        {s->id, s->join_stored, s->created_ms, ToApiJson(s->request), s->config});
    if (!persisted.ok())
      BIONIC_LOG(Error) << "storing session " << id << ": " << persisted.ToString();
    out->configs.push_back(s->config);
  }
  if (s->map) {
    // The GeoTIFF export outlives the services' memory of the session.
    const Status kept = store_->PutFinalMap(*s->map);
    if (!kept.ok())
      BIONIC_LOG(Warning) << "storing session " << id << "'s map: " << kept.ToString();
  }
  BIONIC_LOG(Info) << "session " << id << " ended";
  PublishEvent(id, "session", "", false, SessionView(*s, false));
  PublishAgents(*s, now_ms, /*at_once=*/true);
  const api::Session view = SessionView(*s, true);
  ArchiveLocked(now_ms, out);
  return view;
}

StatusOr<int64_t> Registry::EndedAt(const std::string& id) const {
  MutexLock lock(&mutex_);
  const SessionRecord* s = Find(id);
  if (s == nullptr) {
    if (const ArchivedSession* archived = FindArchived(id)) return archived->view.ended_unix_ms();
    return Missing(id);
  }
  return s->ended_ms;
}

StatusOr<api::JoinResponse> Registry::Join(const std::string& id, const api::JoinRequest& request,
                                           int64_t now_ms) {
  auto name = NormalizeDisplayName(request.display_name(), "displayName", kMaxDisplayNameChars);
  if (!name.ok()) return name.status();
  const std::string key = NameKey(*name);
  MutexLock lock(&mutex_);
  SessionRecord* s = Find(id);
  if (s == nullptr) return Missing(id);
  if (s->ended_ms != 0) return SessionEnded();
  // Two people with one name cannot be told apart on the map or in the export.
  for (const auto& [aid, other] : s->agents) {
    if (NameKey(other.display_name) == key) {
      return Status::AlreadyExists("the name '" + *name +
                                   "' is taken in this session (or one that looks like it); add "
                                   "an initial or a number");
    }
  }
  // A revoked agent's slot is free again (its record stays: its id is never given twice).
  size_t taking_part = 0;
  for (const auto& [aid, other] : s->agents) taking_part += other.revoked ? 0 : 1;
  BIONIC_RETURN_IF_ERROR(BelowBound(taking_part, options_.max_agents_per_session,
                                    &Status::ResourceExhausted,
                                    "this session has the most agents it can take"));
  BIONIC_RETURN_IF_ERROR(BelowBound(AgentCount(), options_.max_agents, &Status::ResourceExhausted,
                                    "the gateway holds the most agents it can"));
  // One join token shared by the whole team: its bucket bounds how fast agents can be made.
  if (!joins_.Take(id, now_ms)) {
    return Status::ResourceExhausted("too many joins to this session; wait a moment");
  }
  AgentRecord a;
  a.agent_id = "a";
  a.agent_id += std::to_string(s->agents.size() + 1);
  const std::string token = RandomToken(32);
  a.token_hash = TokenHash(token);
  a.display_name = *name;
  a.joined_ms = now_ms;
  const Status stored = store_->PutAgent(
      {id, a.agent_id, StoredAgentToken::OfHash(a.token_hash), a.display_name, now_ms});
  if (!stored.ok()) return Status::Unavailable("cannot store the agent: " + stored.message());
  s->agent_of_token[a.token_hash] = a.agent_id;
  const std::string agent_id = a.agent_id;
  s->agents[agent_id] = a;
  BIONIC_LOG(Info) << "session " << id << ": " << agent_id << " (" << a.display_name << ") joined";
  api::JoinResponse response;
  response.set_agent_id(agent_id);
  response.set_agent_token(token);
  *response.mutable_session() = SessionView(*s, false);
  PublishAgents(*s, now_ms, /*at_once=*/true);
  return response;
}

Status Registry::RevokeAgent(const std::string& id, const std::string& agent_id, int64_t now_ms,
                             Outbox* out) {
  MutexLock lock(&mutex_);
  SessionRecord* s = nullptr;
  AgentRecord* agent = nullptr;
  BIONIC_RETURN_IF_ERROR(FindAgent(id, agent_id, &s, &agent));
  AgentRecord& a = *agent;
  if (a.revoked) return Status::Ok();
  const Status stored =
      store_->SetAgentToken(id, agent_id, StoredAgentToken::Revoked(id, agent_id));
  if (!stored.ok()) return Status::Unavailable("cannot store the revocation: " + stored.message());
  s->agent_of_token.erase(a.token_hash);
  a.token_hash.clear();
  a.revoked = true;
  a.left = true;
  out->states.push_back(StateMessage(*s, a, now_ms));
  BIONIC_LOG(Info) << "session " << id << ": " << agent_id << "'s token revoked";
  PublishEvent(id, kAccessEvent, "", false, api::Error());
  PublishAgents(*s, now_ms, /*at_once=*/true);
  return Status::Ok();
}

StatusOr<api::CreateSessionResponse> Registry::RotateJoinToken(const std::string& id) {
  MutexLock lock(&mutex_);
  SessionRecord* s = Find(id);
  if (s == nullptr) return Missing(id);
  const std::string join_stored = JoinTokens::NewStored();
  const std::string token = JoinTokens::Derive(options_.join_key, id, join_stored);
  const Status stored = store_->SetJoinToken(id, join_stored);
  if (!stored.ok()) return Status::Unavailable("cannot store the join token: " + stored.message());
  s->join_stored = join_stored;
  s->join_token = token;
  s->join_hash = TokenHash(token);
  BIONIC_LOG(Info) << "session " << id << ": join token replaced";
  PublishEvent(id, kAccessEvent, "", false, api::Error());
  api::CreateSessionResponse response;
  *response.mutable_session() = SessionView(*s, true);
  response.set_join_url(JoinUrlOf(options_.public_base_url, id, token));
  response.set_join_token(token);
  return response;
}

Status Registry::RateLimit(const std::string& id, const std::string& agent_id, int64_t now_ms) {
  MutexLock lock(&mutex_);
  const SessionRecord* s = Find(id);
  // Only agents that exist get a bucket, so the limiter holds at most max_agents of them.
  if (s == nullptr || !s->agents.count(agent_id)) return Status::Ok();
  if (!agent_requests_.Take(id + "/" + agent_id, now_ms)) {
    return Status::ResourceExhausted("too many requests from this agent (at most " +
                                     std::to_string(static_cast<int>(options_.rate_per_s)) +
                                     " per second); wait a moment");
  }
  return Status::Ok();
}

StatusOr<api::AgentStateResponse> Registry::PostState(const std::string& id,
                                                      const std::string& agent_id,
                                                      const api::AgentStateRequest& request,
                                                      int64_t now_ms, Outbox* out) {
  BIONIC_RETURN_IF_ERROR(CheckFix(request.fix()));
  MutexLock lock(&mutex_);
  SessionRecord* s = nullptr;
  AgentRecord* agent = nullptr;
  BIONIC_RETURN_IF_ERROR(FindAgent(id, agent_id, &s, &agent));
  if (s->ended_ms != 0) return SessionEnded();
  // Only a fix within the session's GPS limit places a centred grid: a coarse first fix (a
  // phone's first, from the network) would put the field hundreds of metres off.
  if (!s->spec && request.fix().accuracy_m() <= s->request.max_gps_accuracy_m()) {
    BIONIC_RETURN_IF_ERROR(
        DefineCentredGrid(s, request.fix().lat_deg(), request.fix().lon_deg(), out));
  }
  AgentRecord& a = *agent;
  a.fix = request.fix();
  a.has_fix = true;
  a.last_seen_ms = now_ms;
  a.left = false;
  const msg::AgentState state = StateMessage(*s, a, now_ms);
  // Without a grid nobody plans for the session yet: the state stays here until one exists.
  if (s->spec) out->states.push_back(state);
  api::AgentStateResponse response;
  response.set_in_field(state.position().col() >= 0);
  if (response.in_field())
    *response.mutable_cell() = CellOf(state.position().col(), state.position().row());
  if (a.goal) *response.mutable_goal() = GoalView(*a.goal);
  *response.mutable_session() = SessionView(*s, false);
  PublishAgents(*s, now_ms, /*at_once=*/false);
  return response;
}

StatusOr<api::AgentList> Registry::Agents(const std::string& id, int64_t now_ms) const {
  MutexLock lock(&mutex_);
  const SessionRecord* s = Find(id);
  if (s == nullptr) return Missing(id);
  return AgentList(*s, now_ms);
}

void Registry::ExpireSilentAgents(int64_t now_ms, Outbox* out) {
  MutexLock lock(&mutex_);
  for (auto& [id, s] : sessions_) {
    for (auto& [aid, a] : s.agents) {
      if (a.left || a.last_seen_ms == 0 || now_ms - a.last_seen_ms <= options_.agent_silence_ms) {
        continue;
      }
      a.left = true;
      out->states.push_back(StateMessage(s, a, now_ms));
      BIONIC_LOG(Info) << "session " << id << ": " << aid << " silent, leaving the partition";
      s.agents_changed = true;
    }
    if (s.agents_changed) PublishAgents(s, now_ms, /*at_once=*/false);
  }
}

void Registry::PublishAgents(SessionRecord& s, int64_t now_ms, bool at_once) {
  if (!at_once && now_ms - s.agents_event_ms < options_.agents_event_interval_ms) {
    s.agents_changed = true;
    return;
  }
  PublishEvent(s.id, "agents", "", true, AgentList(s, now_ms));
  s.agents_event_ms = now_ms;
  s.agents_changed = false;
}

void Registry::FlushAgentEvents(int64_t now_ms) {
  MutexLock lock(&mutex_);
  for (auto& [id, s] : sessions_) {
    if (s.agents_changed) PublishAgents(s, now_ms, /*at_once=*/false);
  }
}

void Registry::PublishEvent(const std::string& session, const std::string& type,
                            const std::string& agent, bool dashboard_only,
                            const google::protobuf::Message& data) {
  Event e;
  e.session_id = session;
  e.type = type;
  e.agent_id = agent;
  e.dashboard_only = dashboard_only;
  e.data = ToApiJson(data);
  hub_->Publish(std::move(e));
}

}  // namespace bionic::gateway
