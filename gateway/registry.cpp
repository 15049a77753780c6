#include "gateway/registry.h"

#include <google/protobuf/util/json_util.h>
#include <openssl/crypto.h>
#include <openssl/rand.h>
#include <openssl/sha.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "core/geo.h"
#include "core/log.h"
#include "dds/json_codec.h"
#include "dds/qos.h"
#include "gateway/progress.h"
#include "gateway/secrets.h"
#include "gateway/validation.h"
#include "search/planner.h"

namespace bionic::gateway {

std::string ToApiJson(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.always_print_primitive_fields = true;
  std::string out;
  (void)google::protobuf::util::MessageToJsonString(message, &out, options);
  return out;
}

Status FromApiJson(const std::string& body, google::protobuf::Message* message) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(body, message, options);
  if (!status.ok()) {
    return Status::InvalidArgument("the body is not a valid " + message->GetDescriptor()->name() +
                                   ": " + std::string(status.message()));
  }
  return Status::Ok();
}

namespace {

std::string Hex(const unsigned char* data, size_t size) {
  std::string out;
  char hex[3];
  for (size_t i = 0; i < size; ++i) {
    std::snprintf(hex, sizeof hex, "%02x", data[i]);
    out += hex;
  }
  return out;
}

// In the agents table: "sha256:<hex>" for a token, "revoked:<session>:<agent>" for none (the
// column is unique); a bare token is from before tokens were hashed and is hashed on load.
constexpr char kHashPrefix[] = "sha256:";
constexpr char kRevokedPrefix[] = "revoked:";
// In the sessions table: "hmac:<nonce>", from which the join token is derived with the join
// key; a bare value is a token from before, kept until the join token is replaced.
constexpr char kDerivedPrefix[] = "hmac:";

}  // namespace

std::string RandomToken(size_t bytes) {
  std::vector<unsigned char> raw(bytes);
  if (RAND_bytes(raw.data(), static_cast<int>(raw.size())) != 1) {
    BIONIC_LOG(Error) << "OpenSSL RAND_bytes failed: no random source for tokens; stopping";
    std::abort();
  }
  return Hex(raw.data(), raw.size());
}

std::string TokenHash(const std::string& token) {
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(token.data()), token.size(), digest);
  return Hex(digest, sizeof digest);
}

bool ConstantTimeEquals(const std::string& a, const std::string& b) {
  return a.size() == b.size() && CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

namespace {

// The phone's own reading id: measurement ids of phone readings are "<agent id>:<reading id>";
// those of simulated agents or replays, published straight to DDS, are shown as they are.
std::string ReadingIdOf(const std::string& measurement_id, const std::string& agent_id) {
  const std::string prefix = agent_id + ":";
  return measurement_id.compare(0, prefix.size(), prefix) == 0
             ? measurement_id.substr(prefix.size())
             : measurement_id;
}

std::string Hash(const api::MeasurementRequest& r) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, "%.17g|%.17g|%.17g|%.17g|%lld|%.17g|%.17g|%.17g|%s|%s",
                r.value(), r.fix().lat_deg(), r.fix().lon_deg(), r.fix().accuracy_m(),
                static_cast<long long>(r.taken_unix_ms()),
                r.sensor().has_vwc_m3m3() ? r.sensor().vwc_m3m3() : -1e300,
                r.sensor().has_temperature_c() ? r.sensor().temperature_c() : -1e300,
                r.sensor().has_ec_us_cm() ? r.sensor().ec_us_cm() : -1e300,
                r.sensor().sensor_id().c_str(), r.source().c_str());
  return buffer;
}

// Names compare without case and surrounding spaces: "ana " and "Ana" are one person to a reader.
bool SameName(const std::string& a, const std::string& b) {
  auto trimmed = [](const std::string& s) {
    const size_t first = s.find_first_not_of(' ');
    if (first == std::string::npos) return std::string();
    std::string t = s.substr(first, s.find_last_not_of(' ') - first + 1);
    std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
    return t;
  };
  return trimmed(a) == trimmed(b);
}

api::Cell CellOf(int col, int row) {
  api::Cell c;
  c.set_col(col);
  c.set_row(row);
  return c;
}

}  // namespace

Registry::Registry(GatewayStore* store, EventHub* hub, const RegistryOptions& options)
    : store_(store),
      hub_(hub),
      options_(options),
      admin_hash_(options.admin_token.empty() ? "" : TokenHash(options.admin_token)),
      laptop_hash_(options.laptop_key.empty() ? "" : TokenHash(options.laptop_key)),
      started_ms_(0) {}

StatusOr<std::unique_ptr<Registry>> Registry::Create(GatewayStore* store, EventHub* hub,
                                                     const RegistryOptions& options,
                                                     Outbox* recovered) {
  if (options.join_key.empty()) {
    return Status::InvalidArgument(
        "RegistryOptions.join_key is required (join tokens are derived)");
  }
  std::unique_ptr<Registry> registry(new Registry(store, hub, options));
  registry->started_ms_ = std::chrono::duration_cast<std::chrono::milliseconds>(
                              std::chrono::system_clock::now().time_since_epoch())
                              .count();
  BIONIC_RETURN_IF_ERROR(registry->Load(recovered));
  return registry;
}

// Sessions, agents and the journal from the gateway's store: a restarted gateway serves the
// same tokens and republishes, first, every reading the recorder has not confirmed, then the
// confirmed ones of active sessions (for a recorder whose store was restored from a backup).
// An ended session's confirmed readings are the recorder's to keep.
Status Registry::Load(Outbox* recovered) {
  auto sessions = store_->Sessions();
  if (!sessions.ok()) return sessions.status();
  for (const StoredSession& stored : *sessions) {
    Session& s = sessions_[stored.session_id];
    s.id = stored.session_id;
    s.join_stored = stored.join_token;
    s.join_token = JoinToken(s.id, s.join_stored);
    s.join_hash = TokenHash(s.join_token);
    s.join_tokens = options_.join_burst;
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
    Session* s = Find(stored.session_id);
    if (s == nullptr) continue;
    Agent& a = s->agents[stored.agent_id];
    a.agent_id = stored.agent_id;
    a.display_name = stored.display_name;
    a.joined_ms = stored.joined_unix_ms;
    a.tokens = options_.rate_burst;
    if (stored.token.rfind(kRevokedPrefix, 0) == 0) {
      a.revoked = true;
      a.left = true;
    } else if (stored.token.rfind(kHashPrefix, 0) == 0) {
      a.token_hash = stored.token.substr(sizeof kHashPrefix - 1);
    } else {
      // Stored before tokens were hashed: hash it, and keep only the hash from now on.
      a.token_hash = TokenHash(stored.token);
      const Status rewritten = store_->SetAgentToken(s->id, a.agent_id, kHashPrefix + a.token_hash);
      if (!rewritten.ok()) return rewritten.WithContext("hashing stored agent tokens");
    }
    if (!a.revoked) s->agent_of_token[a.token_hash] = a.agent_id;
  }
  auto ends = store_->SessionEnds();
  if (!ends.ok()) return ends.status();
  for (const auto& [id, ended_ms] : *ends) {
    if (Session* s = Find(id)) s->ended_ms = ended_ms;
  }
  auto journal = store_->JournalEntries();
  if (!journal.ok()) return journal.status();
  std::vector<msg::Measurement> confirmed;
  for (const JournalEntry& entry : *journal) {
    Session* s = Find(entry.reading.session_id());
    if (s == nullptr) continue;
    auto agent = s->agents.find(entry.reading.agent_id());
    if (agent != s->agents.end()) {
      agent->second.readings = std::max(agent->second.readings, entry.reading.agent_seq());
    }
    if (agent != s->agents.end()) {
      // "Last seen" and the position survive a restart: the newest reading is the best record
      // of them the gateway kept (positions between readings are not written to disk).
      Agent& a = agent->second;
      if (entry.reading.published_unix_ms() > a.last_seen_ms) {
        a.last_seen_ms = entry.reading.published_unix_ms();
        a.fix.set_lat_deg(entry.reading.fix().lat_deg());
        a.fix.set_lon_deg(entry.reading.fix().lon_deg());
        a.fix.set_accuracy_m(entry.reading.fix().accuracy_m());
        a.has_fix = true;
      }
    }
    s->journaled[entry.reading.measurement_id()] = {entry.content_hash, entry.reading.agent_seq()};
    s->reading_index[entry.reading.measurement_id()] = s->readings.size();
    s->readings.push_back(entry.reading);
    if (!entry.acknowledged) {
      recovered->readings.push_back(entry.reading);
    } else if (s->ended_ms == 0) {
      confirmed.push_back(entry.reading);
    }
  }
  recovered->readings.insert(recovered->readings.end(), confirmed.begin(), confirmed.end());
  return Status::Ok();
}

Registry::Session* Registry::Find(const std::string& id) {
  auto found = sessions_.find(id);
  return found == sessions_.end() ? nullptr : &found->second;
}

const Registry::Session* Registry::Find(const std::string& id) const {
  auto found = sessions_.find(id);
  return found == sessions_.end() ? nullptr : &found->second;
}

std::string Registry::JoinToken(const std::string& id, const std::string& stored) const {
  if (stored.rfind(kDerivedPrefix, 0) != 0) return stored;
  return DeriveToken(options_.join_key,
                     "join/" + id + "/" + stored.substr(sizeof kDerivedPrefix - 1));
}

StatusOr<Caller> Registry::Authorize(const std::string& session_id, const std::string& token,
                                     bool loopback) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!session_id.empty() && Find(session_id) == nullptr) {
    return Status::NotFound("no session '" + session_id + "'");
  }
  // A session's own token says who is calling, from the laptop too (phones tested on loopback
  // are still agents); without one, the laptop is the admin.
  // Tokens are compared as hashes: the store keeps no agent token, and a lookup by hash tells
  // an attacker nothing about how close a guess was.
  const std::string hash = token.empty() ? "" : TokenHash(token);
  if (!session_id.empty() && !token.empty()) {
    const Session& s = *Find(session_id);
    if (ConstantTimeEquals(hash, s.join_hash)) return Caller{Role::kJoin, ""};
    auto agent = s.agent_of_token.find(hash);
    if (agent != s.agent_of_token.end()) return Caller{Role::kAgent, agent->second};
  }
  if (!admin_hash_.empty() && ConstantTimeEquals(hash, admin_hash_)) {
    return Caller{Role::kAdmin, ""};
  }
  // The laptop key is good only where the laptop's own pages and tools call from.
  if (loopback && !laptop_hash_.empty() && ConstantTimeEquals(hash, laptop_hash_)) {
    return Caller{Role::kAdmin, ""};
  }
  for (const auto& [id, other] : sessions_) {
    if (!token.empty() &&
        (ConstantTimeEquals(hash, other.join_hash) || other.agent_of_token.count(hash))) {
      return Status::PermissionDenied("this token belongs to another session");
    }
  }
  // A token that was sent but is unknown is refused even from the laptop.
  if (!token.empty()) return Status::Unauthenticated("unknown token");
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
  api::CreateSessionRequest r = request;
  if (!r.name().empty()) BIONIC_RETURN_IF_ERROR(CheckText(r.name(), "name", 64));
  if (r.variable().empty()) r.set_variable("vwc");
  BIONIC_RETURN_IF_ERROR(CheckId(r.variable(), "variable", 32));
  if (r.unit().empty() && r.variable() == "vwc") r.set_unit("m3/m3");
  if (!r.unit().empty()) BIONIC_RETURN_IF_ERROR(CheckText(r.unit(), "unit", 16));
  if (r.value_min() == 0.0 && r.value_max() == 0.0) r.set_value_max(0.7);
  if (!std::isfinite(r.value_min()) || !std::isfinite(r.value_max()) ||
      !(r.value_min() < r.value_max())) {
    return Status::InvalidArgument("valueMin must be below valueMax");
  }
  if (r.strategy().empty()) r.set_strategy("sbs");
  BIONIC_RETURN_IF_ERROR(search::ParseStrategy(r.strategy()).status());
  if (r.variogram_model().empty()) r.set_variogram_model("spherical");
  BIONIC_RETURN_IF_ERROR(geostat::ParseModelType(r.variogram_model()).status());
  if (r.max_gps_accuracy_m() == 0.0) r.set_max_gps_accuracy_m(25.0);
  if (!(r.max_gps_accuracy_m() > 0.0 && r.max_gps_accuracy_m() <= 1000.0)) {
    return Status::InvalidArgument("maxGpsAccuracyM must be in (0, 1000] metres");
  }
  // The grid: fixed now, or centred on the first agent.
  const bool fixed = r.has_grid() && r.grid().width_cells() > 0;
  const double cell = fixed ? r.grid().cell_size_m() : r.cell_size_m();
  const uint32_t width = fixed ? r.grid().width_cells() : r.width_cells();
  const uint32_t height = fixed ? r.grid().height_cells() : r.height_cells();
  if (!fixed && !r.centre_on_first_agent()) {
    return Status::InvalidArgument(
        "give a grid, or centreOnFirstAgent with cellSizeM, "
        "widthCells and heightCells");
  }
  if (!(cell >= 0.5 && cell <= 1000.0)) {
    return Status::InvalidArgument("the cell size must be between 0.5 and 1000 metres");
  }
  if (width < 2 || height < 2 || width > 1000 || height > 1000) {
    return Status::InvalidArgument("the grid must have 2 to 1000 cells on each side");
  }
  if (static_cast<int64_t>(width) * height > options_.max_grid_cells) {
    return Status::InvalidArgument("the grid may have at most " +
                                   std::to_string(options_.max_grid_cells) +
                                   " cells (width × height)");
  }
  if (fixed && !ValidLatLon(r.grid().origin_lat_deg(), r.grid().origin_lon_deg())) {
    return Status::InvalidArgument("grid.originLatDeg/originLonDeg must be a WGS84 position");
  }
  for (const api::Cell& c : r.obstacles()) {
    if (c.col() < 0 || c.row() < 0 || c.col() >= static_cast<int>(width) ||
        c.row() >= static_cast<int>(height)) {
      return Status::InvalidArgument("obstacle cell (" + std::to_string(c.col()) + ", " +
                                     std::to_string(c.row()) + ") is outside the grid");
    }
  }
  if (static_cast<size_t>(r.obstacles_size()) >= static_cast<size_t>(width) * height) {
    return Status::InvalidArgument("obstacles cover the whole grid");
  }
  if (!r.has_grid()) {
    r.mutable_grid()->set_cell_size_m(cell);
    r.mutable_grid()->set_width_cells(width);
    r.mutable_grid()->set_height_cells(height);
  }

  std::lock_guard<std::mutex> lock(mutex_);
  if (sessions_.size() >= static_cast<size_t>(options_.max_sessions)) {
    return Status::ResourceExhausted("the gateway holds the most sessions it can (" +
                                     std::to_string(options_.max_sessions) + ")");
  }
  std::string id;
  do {
    id = "s-" + RandomToken(3);
  } while (sessions_.count(id));
  Session& s = sessions_[id];
  s.id = id;
  s.join_stored = kDerivedPrefix + RandomToken(16);
  s.join_token = JoinToken(id, s.join_stored);
  s.join_hash = TokenHash(s.join_token);
  s.join_tokens = options_.join_burst;
  s.join_bucket_ms = now_ms;
  s.created_ms = now_ms;
  s.request = r;
  if (s.request.name().empty()) s.request.set_name("Session " + id);
  StoredSession stored{id, s.join_stored, now_ms, ToApiJson(s.request), std::nullopt};
  if (fixed) {
    auto config =
        MakeGrid(s, r.grid().origin_lat_deg(), r.grid().origin_lon_deg(), /*centred=*/false);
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
  response.set_join_url(options_.public_base_url + "/app/#s=" + id + "&t=" + s.join_token);
  response.set_join_token(s.join_token);
  return response;
}

// `lat/lon`: the grid origin for a fixed grid, or (for a centred session) its centre.
StatusOr<msg::SessionConfig> Registry::MakeGrid(const Session& session, double lat_deg,
                                                double lon_deg, bool centred) const {
  const Session* s = &session;
  const api::CreateSessionRequest& r = s->request;
  const double cell = r.grid().cell_size_m();
  const int w = static_cast<int>(r.grid().width_cells()),
            h = static_cast<int>(r.grid().height_cells());
  LatLon origin{lat_deg, lon_deg};
  if (centred) {
    // The first agent stands at the centre: the origin is half the grid south-west of it.
    origin = LocalFrame(lat_deg, lon_deg).ToWgs84(-0.5 * w * cell, -0.5 * h * cell);
  }
  session::SessionSpec spec;
  spec.session_id = s->id;
  spec.revision = 1;
  spec.origin_lat_deg = origin.lat_deg;
  spec.origin_lon_deg = origin.lon_deg;
  spec.grid.width = w;
  spec.grid.height = h;
  spec.grid.cell_size_m = cell;
  spec.obstacles = fields::ObstacleMask::None(w, h);
  for (const api::Cell& c : r.obstacles()) {
    spec.obstacles.blocked[static_cast<size_t>(c.row()) * w + c.col()] = 1;
  }
  spec.strategy = *search::ParseStrategy(r.strategy());
  if (r.has_weights()) {
    const api::Weights& wt = r.weights();
    spec.weights = {wt.expected_value(),   wt.uncertainty(),         wt.prefer_center(),
                    wt.prefer_closeness(), wt.prefer_current_goal(), wt.step_cost()};
  } else {
    spec.weights = search::SbsWeights::PaperDefaults(1);
    spec.auto_goal_weight = true;
  }
  spec.value_min = r.value_min();
  spec.value_max = r.value_max();
  spec.reading_budget = r.reading_budget();
  spec.variogram_model = *geostat::ParseModelType(r.variogram_model());
  msg::SessionConfig config = session::ConfigFromSpec(spec);
  config.name(r.name());
  config.variable(r.variable());
  config.unit(r.unit());
  config.created_unix_ms(s->created_ms);
  auto checked = session::SpecFromConfig(config);
  if (!checked.ok()) return checked.status();
  return config;
}

void Registry::CommitGrid(Session* s, const msg::SessionConfig& config, Outbox* out) {
  s->spec = *session::SpecFromConfig(config);  // MakeGrid checked it
  s->config = config;
  out->configs.push_back(config);
  PublishEvent(s->id, "session", "", false, SessionView(*s, false));
}

Status Registry::DefineCentredGrid(Session* s, double lat_deg, double lon_deg, Outbox* out) {
  auto config = MakeGrid(*s, lat_deg, lon_deg, /*centred=*/true);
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
  for (const auto& [id, s] : sessions_) n += s.journaled.size();
  return n;
}

api::Session Registry::SessionView(const Session& s, bool admin) const {
  api::Session v;
  v.set_session_id(s.id);
  v.set_name(s.request.name());
  v.set_variable(s.request.variable());
  v.set_unit(s.request.unit());
  v.set_value_min(s.request.value_min());
  v.set_value_max(s.request.value_max());
  v.set_strategy(s.request.strategy());
  v.set_reading_budget(s.request.reading_budget());
  v.set_active(s.ended_ms == 0);
  v.set_ended_unix_ms(s.ended_ms);
  v.set_created_unix_ms(s.created_ms);
  v.set_max_gps_accuracy_m(s.request.max_gps_accuracy_m());
  *v.mutable_obstacles() = s.request.obstacles();
  v.set_grid_defined(s.spec.has_value());
  api::Grid* g = v.mutable_grid();
  g->set_cell_size_m(s.request.grid().cell_size_m());
  g->set_width_cells(s.request.grid().width_cells());
  g->set_height_cells(s.request.grid().height_cells());
  if (s.spec) {
    g->set_origin_lat_deg(s.spec->origin_lat_deg);
    g->set_origin_lon_deg(s.spec->origin_lon_deg);
    const search::SbsWeights w = s.spec->WeightsFor(static_cast<int>(s.agents.size()));
    api::Weights* wt = v.mutable_weights();
    wt->set_expected_value(w.expected_value);
    wt->set_uncertainty(w.uncertainty);
    wt->set_prefer_center(w.prefer_center);
    wt->set_prefer_closeness(w.prefer_closeness);
    wt->set_prefer_current_goal(w.prefer_current_goal);
    wt->set_step_cost(w.step_cost);
  }
  v.set_agents(static_cast<uint32_t>(s.agents.size()));
  v.set_readings(static_cast<uint32_t>(s.readings.size()));
  if (admin) v.set_join_url(options_.public_base_url + "/app/#s=" + s.id + "&t=" + s.join_token);
  return v;
}

api::SessionList Registry::ListSessions() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<const Session*> list;
  for (const auto& [id, s] : sessions_) list.push_back(&s);
  std::sort(list.begin(), list.end(),
            [](const Session* a, const Session* b) { return a->created_ms > b->created_ms; });
  api::SessionList out;
  for (const Session* s : list) *out.add_sessions() = SessionView(*s, true);
  return out;
}

StatusOr<api::Session> Registry::GetSession(const std::string& id, bool admin) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Session* s = Find(id);
  if (s == nullptr) return Status::NotFound("no session '" + id + "'");
  return SessionView(*s, admin);
}

StatusOr<std::string> Registry::JoinUrl(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Session* s = Find(id);
  if (s == nullptr) return Status::NotFound("no session '" + id + "'");
  return options_.public_base_url + "/app/#s=" + id + "&t=" + s->join_token;
}

StatusOr<api::Session> Registry::EndSession(const std::string& id, int64_t now_ms, Outbox* out) {
  std::lock_guard<std::mutex> lock(mutex_);
  Session* s = Find(id);
  if (s == nullptr) return Status::NotFound("no session '" + id + "'");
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
  BIONIC_LOG(Info) << "session " << id << " ended";
  PublishEvent(id, "session", "", false, SessionView(*s, false));
  PublishAgents(*s, now_ms, /*at_once=*/true);
  return SessionView(*s, true);
}

StatusOr<int64_t> Registry::EndedAt(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Session* s = Find(id);
  if (s == nullptr) return Status::NotFound("no session '" + id + "'");
  return s->ended_ms;
}

StatusOr<Registry::ExportInfo> Registry::ExportInfoOf(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Session* s = Find(id);
  if (s == nullptr) return Status::NotFound("no session '" + id + "'");
  ExportInfo info;
  info.name = s->request.name();
  info.variable = s->request.variable();
  info.unit = s->request.unit();
  info.created_ms = s->created_ms;
  for (const auto& [aid, a] : s->agents) info.display_names[aid] = a.display_name;
  info.spec = s->spec;
  return info;
}

StatusOr<api::JoinResponse> Registry::Join(const std::string& id, const api::JoinRequest& request,
                                           int64_t now_ms) {
  BIONIC_RETURN_IF_ERROR(CheckText(request.display_name(), "displayName", kMaxDisplayNameChars));
  std::lock_guard<std::mutex> lock(mutex_);
  Session* s = Find(id);
  if (s == nullptr) return Status::NotFound("no session '" + id + "'");
  if (s->ended_ms != 0) return Status::FailedPrecondition(kSessionEndedMessage);
  // Two people with one name cannot be told apart on the map or in the export.
  for (const auto& [aid, other] : s->agents) {
    if (SameName(other.display_name, request.display_name())) {
      return Status::AlreadyExists("the name '" + request.display_name() +
                                   "' is taken in this session; add an initial or a number");
    }
  }
  if (s->agents.size() >= static_cast<size_t>(options_.max_agents_per_session)) {
    return Status::ResourceExhausted("this session has the most agents it can take (" +
                                     std::to_string(options_.max_agents_per_session) + ")");
  }
  if (AgentCount() >= static_cast<size_t>(options_.max_agents)) {
    return Status::ResourceExhausted("the gateway holds the most agents it can (" +
                                     std::to_string(options_.max_agents) + ")");
  }
  // One join token shared by the whole team: its bucket bounds how fast agents can be made.
  s->join_tokens =
      std::min(options_.join_burst,
               s->join_tokens + (now_ms - s->join_bucket_ms) / 1000.0 * options_.join_rate_per_s);
  s->join_bucket_ms = now_ms;
  if (s->join_tokens < 1.0) {
    return Status::ResourceExhausted("too many joins to this session; wait a moment");
  }
  s->join_tokens -= 1.0;
  Agent a;
  a.agent_id = "a";
  a.agent_id += std::to_string(s->agents.size() + 1);
  const std::string token = RandomToken(32);
  a.token_hash = TokenHash(token);
  a.display_name = request.display_name();
  a.joined_ms = now_ms;
  a.tokens = options_.rate_burst;
  a.bucket_ms = now_ms;
  const Status stored =
      store_->PutAgent({id, a.agent_id, kHashPrefix + a.token_hash, a.display_name, now_ms});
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
  std::lock_guard<std::mutex> lock(mutex_);
  Session* s = Find(id);
  if (s == nullptr) return Status::NotFound("no session '" + id + "'");
  auto found = s->agents.find(agent_id);
  if (found == s->agents.end()) return Status::NotFound("no agent '" + agent_id + "'");
  Agent& a = found->second;
  if (a.revoked) return Status::Ok();
  const Status stored =
      store_->SetAgentToken(id, agent_id, std::string(kRevokedPrefix) + id + ":" + agent_id);
  if (!stored.ok()) return Status::Unavailable("cannot store the revocation: " + stored.message());
  s->agent_of_token.erase(a.token_hash);
  a.token_hash.clear();
  a.revoked = true;
  a.left = true;
  out->states.push_back(StateMessage(*s, a, now_ms));
  BIONIC_LOG(Info) << "session " << id << ": " << agent_id << "'s token revoked";
  PublishAgents(*s, now_ms, /*at_once=*/true);
  return Status::Ok();
}

StatusOr<api::CreateSessionResponse> Registry::RotateJoinToken(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  Session* s = Find(id);
  if (s == nullptr) return Status::NotFound("no session '" + id + "'");
  const std::string join_stored = kDerivedPrefix + RandomToken(16);
  const std::string token = JoinToken(id, join_stored);
  const Status stored = store_->SetJoinToken(id, join_stored);
  if (!stored.ok()) return Status::Unavailable("cannot store the join token: " + stored.message());
  s->join_stored = join_stored;
  s->join_token = token;
  s->join_hash = TokenHash(token);
  BIONIC_LOG(Info) << "session " << id << ": join token replaced";
  api::CreateSessionResponse response;
  *response.mutable_session() = SessionView(*s, true);
  response.set_join_url(options_.public_base_url + "/app/#s=" + id + "&t=" + token);
  response.set_join_token(token);
  return response;
}

Status Registry::RateLimit(const std::string& id, const std::string& agent_id, int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  Session* s = Find(id);
  if (s == nullptr) return Status::Ok();
  auto found = s->agents.find(agent_id);
  if (found == s->agents.end()) return Status::Ok();
  Agent& a = found->second;
  // A token bucket: `rate` per second, `burst` at most.
  a.tokens = std::min(options_.rate_burst,
                      a.tokens + (now_ms - a.bucket_ms) / 1000.0 * options_.rate_per_s);
  a.bucket_ms = now_ms;
  if (a.tokens < 1.0) {
    return Status::ResourceExhausted("too many requests from this agent (at most " +
                                     std::to_string(static_cast<int>(options_.rate_per_s)) +
                                     " per second); wait a moment");
  }
  a.tokens -= 1.0;
  return Status::Ok();
}

msg::AgentState Registry::StateMessage(const Session& s, const Agent& a, int64_t now_ms) const {
  msg::AgentState state;
  state.session_id(s.id);
  state.agent_id(a.agent_id);
  state.stamp_unix_ms(now_ms);
  state.display_name(a.display_name);
  state.status(a.left ? msg::AGENT_LEFT : msg::AGENT_ACTIVE);
  state.fix().lat_deg(a.fix.lat_deg());
  state.fix().lon_deg(a.fix.lon_deg());
  state.fix().accuracy_m(a.fix.accuracy_m());
  state.heading_deg(a.fix.has_heading_deg() ? a.fix.heading_deg() : std::nan(""));
  state.readings(a.readings);
  state.source("phone");
  state.position().col(-1);
  state.position().row(-1);
  if (s.spec && a.has_fix) {
    double x, y;
    s.spec->frame().ToLocal(a.fix.lat_deg(), a.fix.lon_deg(), &x, &y);
    state.position().east_m(x);
    state.position().north_m(y);
    int col, row;
    if (s.spec->grid.CellOf(x, y, &col, &row)) {
      state.position().col(col);
      state.position().row(row);
    }
  }
  return state;
}

StatusOr<api::AgentStateResponse> Registry::PostState(const std::string& id,
                                                      const std::string& agent_id,
                                                      const api::AgentStateRequest& request,
                                                      int64_t now_ms, Outbox* out) {
  BIONIC_RETURN_IF_ERROR(CheckFix(request.fix()));
  std::lock_guard<std::mutex> lock(mutex_);
  Session* s = Find(id);
  if (s == nullptr) return Status::NotFound("no session '" + id + "'");
  auto found = s->agents.find(agent_id);
  if (found == s->agents.end()) return Status::NotFound("no agent '" + agent_id + "'");
  if (s->ended_ms != 0) return Status::FailedPrecondition(kSessionEndedMessage);
  if (!s->spec) {
    BIONIC_RETURN_IF_ERROR(
        DefineCentredGrid(s, request.fix().lat_deg(), request.fix().lon_deg(), out));
  }
  Agent& a = found->second;
  a.fix = request.fix();
  a.has_fix = true;
  a.last_seen_ms = now_ms;
  a.left = false;
  const msg::AgentState state = StateMessage(*s, a, now_ms);
  out->states.push_back(state);
  api::AgentStateResponse response;
  response.set_in_field(state.position().col() >= 0);
  if (response.in_field())
    *response.mutable_cell() = CellOf(state.position().col(), state.position().row());
  if (a.goal) *response.mutable_goal() = GoalView(*a.goal);
  *response.mutable_session() = SessionView(*s, false);
  PublishAgents(*s, now_ms, /*at_once=*/false);
  return response;
}

StatusOr<MeasurementOutcome> Registry::PostMeasurement(const std::string& id,
                                                       const std::string& agent_id,
                                                       const api::MeasurementRequest& r,
                                                       int64_t now_ms, Outbox* out) {
  BIONIC_RETURN_IF_ERROR(CheckId(r.reading_id(), "readingId", kMaxReadingIdLength));
  BIONIC_RETURN_IF_ERROR(CheckFix(r.fix()));
  BIONIC_RETURN_IF_ERROR(CheckTimestamp(r.taken_unix_ms(), now_ms, options_.max_reading_age_ms,
                                        options_.max_reading_ahead_ms, "takenUnixMs"));
  if (!std::isfinite(r.value())) return Status::InvalidArgument("value must be a finite number");
  BIONIC_RETURN_IF_ERROR(CheckSensor(r.sensor()));
  if (!r.source().empty() && r.source() != "ble" && r.source() != "manual") {
    return Status::InvalidArgument("source must be \"ble\" or \"manual\"");
  }
  std::unique_lock<std::mutex> lock(mutex_);
  Session* s = Find(id);
  if (s == nullptr) return Status::NotFound("no session '" + id + "'");
  auto found = s->agents.find(agent_id);
  if (found == s->agents.end()) return Status::NotFound("no agent '" + agent_id + "'");
  Agent& a = found->second;
  const std::string measurement_id = agent_id + ":" + r.reading_id();
  const std::string hash = Hash(r);
  if (s->in_flight.count(measurement_id)) {
    return Status::Unavailable("readingId " + r.reading_id() +
                               " is being stored at this moment; send it again shortly");
  }
  // The journal's index, kept in memory: a retry is recognised without a disk read.
  auto existing = s->journaled.find(measurement_id);
  if (existing != s->journaled.end()) {
    if (existing->second.content_hash != hash) {
      return Status::AlreadyExists("readingId " + r.reading_id() +
                                   " was sent before with other content");
    }
    MeasurementOutcome outcome;
    outcome.response.set_accepted(true);
    outcome.response.set_duplicate(true);
    outcome.response.set_reading_id(r.reading_id());
    outcome.response.set_agent_seq(existing->second.agent_seq);
    if (a.goal) *outcome.response.mutable_goal() = GoalView(*a.goal);
    return outcome;
  }
  // A reading taken before the end (waiting in an outbox) is still taken; a later one is not.
  if (s->ended_ms != 0 && (r.taken_unix_ms() > s->ended_ms || !s->spec)) {
    return Status::FailedPrecondition(kSessionEndedMessage);
  }
  if (s->readings.size() >= static_cast<size_t>(options_.max_readings_per_session)) {
    return Status::FailedPrecondition("this session holds the most readings it can (" +
                                      std::to_string(options_.max_readings_per_session) + ")");
  }
  if (ReadingCount() >= static_cast<size_t>(options_.max_readings)) {
    return Status::FailedPrecondition("the gateway holds the most readings it can (" +
                                      std::to_string(options_.max_readings) + ")");
  }
  if (!s->spec) {
    BIONIC_RETURN_IF_ERROR(DefineCentredGrid(s, r.fix().lat_deg(), r.fix().lon_deg(), out));
  }
  session::SessionSpec spec = *s->spec;
  spec.active = true;  // checked above: an ended session still takes what was taken before
  if (r.fix().accuracy_m() > s->request.max_gps_accuracy_m()) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer,
                  "GPS accuracy %.1f m is worse than this session allows (%.1f m); wait for a "
                  "better fix",
                  r.fix().accuracy_m(), s->request.max_gps_accuracy_m());
    return Status::OutOfRange(buffer);
  }
  msg::Measurement m;
  m.session_id(id);
  m.measurement_id(measurement_id);
  m.agent_id(agent_id);
  m.agent_seq(std::max(a.readings, a.reserved_seq) + 1);
  m.taken_unix_ms(r.taken_unix_ms());
  m.published_unix_ms(now_ms);
  m.fix().lat_deg(r.fix().lat_deg());
  m.fix().lon_deg(r.fix().lon_deg());
  m.fix().accuracy_m(r.fix().accuracy_m());
  double x, y;
  spec.frame().ToLocal(r.fix().lat_deg(), r.fix().lon_deg(), &x, &y);
  m.position().east_m(x);
  m.position().north_m(y);
  m.value(r.value());
  m.vwc_m3m3(r.sensor().has_vwc_m3m3() ? r.sensor().vwc_m3m3() : std::nan(""));
  m.temperature_c(r.sensor().has_temperature_c() ? r.sensor().temperature_c() : std::nan(""));
  m.ec_us_cm(r.sensor().has_ec_us_cm() ? r.sensor().ec_us_cm() : std::nan(""));
  m.sensor_id(r.sensor().sensor_id());
  m.source(r.source().empty() ? "phone" : r.source());
  int col = -1, row = -1;
  const session::Rejection rejection = session::CheckReading(spec, m, &col, &row);
  switch (rejection) {
    case session::Rejection::kNone:
      break;
    case session::Rejection::kOutsideGrid:
      return Status::OutOfRange("the position is outside the session's field");
    case session::Rejection::kInObstacle:
      return Status::OutOfRange("the position is in an obstacle cell");
    case session::Rejection::kOutOfRange: {
      char buffer[128];
      std::snprintf(buffer, sizeof buffer, "value must be between %g and %g %s", spec.value_min,
                    spec.value_max, s->request.unit().c_str());
      return Status::OutOfRange(buffer);
    }
    default:
      return Status::InvalidArgument(session::RejectionName(rejection));
  }
  m.position().col(col);
  m.position().row(row);
  a.reserved_seq = m.agent_seq();
  s->in_flight.insert(measurement_id);
  // Journal first: once the phone hears "accepted", the reading survives anything. Without the
  // lock, so that phones posting at the same moment share one disk sync. (Sessions and agents
  // are never removed, so `s` and `a` stay valid.)
  lock.unlock();
  auto journaled = store_->Journal(m, hash);
  lock.lock();
  s->in_flight.erase(measurement_id);
  if (!journaled.ok()) {
    // Not stored, so not counted: the next reading gets this sequence number again.
    if (a.reserved_seq == m.agent_seq()) a.reserved_seq = m.agent_seq() - 1;
    journal_problem_ = "the journal cannot be written: " + journaled.status().message();
    return Status::Unavailable("journal: " + journaled.status().message());
  }
  journal_problem_.clear();
  a.readings = std::max(a.readings, m.agent_seq());
  a.last_seen_ms = now_ms;
  a.fix = r.fix();
  a.has_fix = true;
  s->journaled[measurement_id] = {hash, m.agent_seq()};
  s->reading_index[measurement_id] = s->readings.size();
  s->readings.push_back(m);
  out->readings.push_back(m);
  out->states.push_back(StateMessage(*s, a, now_ms));
  MeasurementOutcome outcome;
  outcome.created = true;
  outcome.response.set_accepted(true);
  outcome.response.set_reading_id(r.reading_id());
  outcome.response.set_agent_seq(m.agent_seq());
  if (a.goal) *outcome.response.mutable_goal() = GoalView(*a.goal);
  api::Reading reading;
  reading.set_reading_id(r.reading_id());
  reading.set_agent_id(agent_id);
  reading.set_agent_seq(m.agent_seq());
  reading.set_taken_unix_ms(m.taken_unix_ms());
  *reading.mutable_fix() = r.fix();
  *reading.mutable_cell() = CellOf(col, row);
  reading.set_value(m.value());
  *reading.mutable_sensor() = r.sensor();
  reading.set_source(m.source());
  reading.set_index(s->readings.size());
  PublishEvent(id, "reading", "", true, reading);
  PublishAgents(*s, now_ms, /*at_once=*/false);
  return outcome;
}

api::Goal Registry::GoalView(const msg::GoalAssignment& g) const {
  api::Goal v;
  v.set_seq(g.seq());
  v.set_map_version(g.map_version());
  *v.mutable_waypoint() = CellOf(g.waypoint().col(), g.waypoint().row());
  v.set_waypoint_lat_deg(g.waypoint_lat_deg());
  v.set_waypoint_lon_deg(g.waypoint_lon_deg());
  *v.mutable_goal() = CellOf(g.goal().col(), g.goal().row());
  v.set_goal_lat_deg(g.goal_lat_deg());
  v.set_goal_lon_deg(g.goal_lon_deg());
  for (const msg::GridCell& c : g.route()) *v.add_route() = CellOf(c.col(), c.row());
  v.set_finished(g.finished());
  v.set_strategy(dds::StrategyName(g.strategy()));
  v.set_issued_unix_ms(g.issued_unix_ms());
  v.set_for_reading_id(ReadingIdOf(g.for_measurement_id(), g.agent_id()));
  return v;
}

StatusOr<api::Goal> Registry::GetGoal(const std::string& id, const std::string& agent_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Session* s = Find(id);
  if (s == nullptr) return Status::NotFound("no session '" + id + "'");
  auto a = s->agents.find(agent_id);
  if (a == s->agents.end()) return Status::NotFound("no agent '" + agent_id + "'");
  if (!a->second.goal) return Status::NotFound("no goal yet");
  return GoalView(*a->second.goal);
}

StatusOr<msg::MapEstimate> Registry::LatestMap(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Session* s = Find(id);
  if (s == nullptr) return Status::NotFound("no session '" + id + "'");
  if (!s->map) return Status::NotFound("no map yet");
  return *s->map;
}

api::AgentInfo Registry::AgentView(const Session& s, const Agent& a, int64_t now_ms) const {
  api::AgentInfo v;
  v.set_agent_id(a.agent_id);
  v.set_display_name(a.display_name);
  v.set_joined_unix_ms(a.joined_ms);
  v.set_last_seen_unix_ms(a.last_seen_ms);
  if (a.has_fix) *v.mutable_fix() = a.fix;
  if (s.spec && a.has_fix) {
    double x, y;
    s.spec->frame().ToLocal(a.fix.lat_deg(), a.fix.lon_deg(), &x, &y);
    int col, row;
    if (s.spec->grid.CellOf(x, y, &col, &row)) *v.mutable_cell() = CellOf(col, row);
  }
  v.set_readings(a.readings);
  if (a.goal) *v.mutable_goal() = GoalView(*a.goal);
  v.set_active(!a.left && a.last_seen_ms > 0 &&
               now_ms - a.last_seen_ms <= options_.agent_active_ms);
  return v;
}

StatusOr<api::AgentList> Registry::Agents(const std::string& id, int64_t now_ms) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Session* s = Find(id);
  if (s == nullptr) return Status::NotFound("no session '" + id + "'");
  api::AgentList list;
  for (const auto& [aid, a] : s->agents) *list.add_agents() = AgentView(*s, a, now_ms);
  return list;
}

StatusOr<api::ReadingList> Registry::Readings(const std::string& id, uint64_t after,
                                              size_t limit) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Session* s = Find(id);
  if (s == nullptr) return Status::NotFound("no session '" + id + "'");
  api::ReadingList list;
  uint64_t index = after;
  for (size_t i = after;
       i < s->readings.size() && static_cast<size_t>(list.readings_size()) < limit; ++i) {
    const msg::Measurement& m = s->readings[i];
    api::Reading* r = list.add_readings();
    r->set_reading_id(ReadingIdOf(m.measurement_id(), m.agent_id()));
    r->set_agent_id(m.agent_id());
    r->set_agent_seq(m.agent_seq());
    r->set_taken_unix_ms(m.taken_unix_ms());
    r->mutable_fix()->set_lat_deg(m.fix().lat_deg());
    r->mutable_fix()->set_lon_deg(m.fix().lon_deg());
    r->mutable_fix()->set_accuracy_m(std::isfinite(m.fix().accuracy_m()) ? m.fix().accuracy_m()
                                                                         : 0.0);
    *r->mutable_cell() = CellOf(m.position().col(), m.position().row());
    r->set_value(m.value());
    if (std::isfinite(m.vwc_m3m3())) r->mutable_sensor()->set_vwc_m3m3(m.vwc_m3m3());
    if (std::isfinite(m.temperature_c())) r->mutable_sensor()->set_temperature_c(m.temperature_c());
    if (std::isfinite(m.ec_us_cm())) r->mutable_sensor()->set_ec_us_cm(m.ec_us_cm());
    r->mutable_sensor()->set_sensor_id(m.sensor_id());
    r->set_source(m.source());
    r->set_index(i + 1);
    index = i + 1;
  }
  list.set_next_after(index);
  return list;
}

StatusOr<std::vector<msg::Measurement>> Registry::AllReadings(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Session* s = Find(id);
  if (s == nullptr) return Status::NotFound("no session '" + id + "'");
  return s->readings;
}

std::vector<Event> Registry::Snapshot(const std::string& id, const std::string& agent_id,
                                      int64_t now_ms) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Event> events;
  const Session* s = Find(id);
  if (s == nullptr) return events;
  events.push_back({0, id, "session", "", false, ToApiJson(SessionView(*s, false))});
  if (!agent_id.empty()) {
    auto a = s->agents.find(agent_id);
    if (a != s->agents.end() && a->second.goal) {
      events.push_back({0, id, "goal", agent_id, false, ToApiJson(GoalView(*a->second.goal))});
    }
  }
  if (s->map) events.push_back({0, id, "map", "", false, ToApiJson(s->map_summary)});
  if (agent_id.empty()) {
    api::AgentList list;
    for (const auto& [aid, a] : s->agents) *list.add_agents() = AgentView(*s, a, now_ms);
    events.push_back({0, id, "agents", "", true, ToApiJson(list)});
  }
  return events;
}

void Registry::set_recovery_problem(const std::string& problem) {
  std::lock_guard<std::mutex> lock(mutex_);
  recovery_problem_ = problem;
}

api::Health Registry::Health(int64_t now_ms, const std::vector<api::Limit>& extra) const {
  std::lock_guard<std::mutex> lock(mutex_);
  api::Health h;
  h.set_version("0.1.0");
  h.set_uptime_s((now_ms - started_ms_) / 1000);
  h.set_sessions(static_cast<uint32_t>(sessions_.size()));
  auto limit = [&h](const std::string& name, uint64_t used, uint64_t max) {
    api::Limit* l = h.add_limits();
    l->set_name(name);
    l->set_used(static_cast<uint32_t>(used));
    l->set_max(static_cast<uint32_t>(max));
  };
  limit("sessions", sessions_.size(), options_.max_sessions);
  limit("agents", AgentCount(), options_.max_agents);
  limit("readings", ReadingCount(), options_.max_readings);
  size_t fullest = 0;
  for (const auto& [id, s] : sessions_) fullest = std::max(fullest, s.readings.size());
  limit("readingsInOneSession", fullest, options_.max_readings_per_session);
  for (const api::Limit& l : extra) *h.add_limits() = l;
  for (const api::Limit& l : h.limits()) {
    if (l.max() > 0 && l.used() >= l.max()) {
      h.add_problems(l.name() + ": the limit of " + std::to_string(l.max()) +
                     " is reached; more are refused");
    }
  }
  if (!journal_problem_.empty()) h.add_problems(journal_problem_);
  if (!recovery_problem_.empty()) h.add_problems(recovery_problem_);
  if (readings_dropped_ > 0) {
    h.add_problems(std::to_string(readings_dropped_) +
                   " readings from DDS were not kept: their session had the most readings it "
                   "can hold");
  }
  for (const char* kind : {"kriging", "planner", "recorder"}) {
    auto seen = services_seen_.find(kind);
    if (seen == services_seen_.end() || now_ms - seen->second > 5000) {
      h.add_problems(std::string("no ") + kind + " service heard from on DDS in the last 5 s");
    }
  }
  auto pending = store_->PendingCount();
  if (pending.ok()) h.set_journal_pending(static_cast<uint32_t>(*pending));
  h.set_status(h.problems_size() == 0 ? "ok" : "degraded");
  h.set_certificate_sha256(certificate_sha256_);
  return h;
}

void Registry::PublishAgents(Session& s, int64_t now_ms, bool at_once) {
  if (!at_once && now_ms - s.agents_event_ms < options_.agents_event_interval_ms) {
    s.agents_changed = true;
    return;
  }
  api::AgentList list;
  for (const auto& [aid, agent] : s.agents) *list.add_agents() = AgentView(s, agent, now_ms);
  PublishEvent(s.id, "agents", "", true, list);
  s.agents_event_ms = now_ms;
  s.agents_changed = false;
}

void Registry::FlushAgentEvents(int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mutex_);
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

void Registry::OnMap(const msg::MapEstimate& map) {
  std::lock_guard<std::mutex> lock(mutex_);
  Session* s = Find(map.session_id());
  if (s == nullptr || !s->spec) return;
  if (s->map && map.version() <= s->map->version()) return;
  if (map.estimate().size() != s->spec->grid.cells()) return;
  s->map = map;
  api::MapSummary summary;
  summary.set_version(map.version());
  summary.set_measurement_count(map.measurement_count());
  api::Variogram* v = summary.mutable_variogram();
  v->set_model(map.variogram().model());
  v->set_nugget(map.variogram().nugget());
  v->set_psill(map.variogram().psill());
  v->set_range_m(map.variogram().range_m());
  v->set_fitted(map.variogram_fitted());
  v->set_converged(map.variogram_converged());
  summary.set_computed_unix_ms(map.computed_unix_ms());
  summary.set_provisional(map.provisional());
  std::set<std::pair<int, int>> cells;
  for (const msg::Measurement& m : s->readings)
    cells.insert({m.position().col(), m.position().row()});
  summary.set_cells_sampled(static_cast<uint32_t>(cells.size()));
  double sum = 0.0;
  size_t free = 0;
  for (size_t g = 0; g < map.variance().size(); ++g) {
    if (s->spec->obstacles.blocked[g]) continue;
    sum += map.variance()[g];
    ++free;
  }
  summary.set_mean_variance(free ? sum / free : 0.0);
  const double reach = 2.0 * s->spec->grid.cell_size_m;
  summary.set_unmapped_reach_m(reach);
  summary.set_unmapped_share(UnmappedShare(*s->spec, s->readings, reach));
  s->map_summary = summary;
  PublishEvent(s->id, "map", "", false, summary);
}

void Registry::OnGoal(const msg::GoalAssignment& goal) {
  std::lock_guard<std::mutex> lock(mutex_);
  Session* s = Find(goal.session_id());
  if (s == nullptr) return;
  auto a = s->agents.find(goal.agent_id());
  if (a == s->agents.end()) return;
  if (a->second.goal && goal.seq() <= a->second.goal->seq()) return;
  a->second.goal = goal;
  PublishEvent(s->id, "goal", goal.agent_id(), false, GoalView(goal));
}

void Registry::OnReading(const msg::Measurement& m, bool from_recorder) {
  std::lock_guard<std::mutex> lock(mutex_);
  Session* s = Find(m.session_id());
  if (s == nullptr) return;
  if (from_recorder && s->agents.count(m.agent_id())) {
    acknowledged_.emplace_back(m.session_id(), m.measurement_id());
  }
  if (s->reading_index.count(m.measurement_id())) return;
  if (s->readings.size() >= static_cast<size_t>(options_.max_readings_per_session)) {
    ++readings_dropped_;
    return;
  }
  s->reading_index[m.measurement_id()] = s->readings.size();
  s->readings.push_back(m);
}

void Registry::FlushAcknowledgments() {
  std::vector<std::pair<std::string, std::string>> batch;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    batch.swap(acknowledged_);
  }
  // Outside the lock: phones' posts need not wait for this write. Should it fail, the entries
  // stay unacknowledged and are only published once more after a restart.
  const Status marked = store_->MarkAcknowledged(batch);
  if (!marked.ok()) BIONIC_LOG(Warning) << "journal: " << marked.ToString();
}

void Registry::OnServiceSeen(const std::string& kind, int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  services_seen_[kind] = now_ms;
}

void Registry::ExpireSilentAgents(int64_t now_ms, Outbox* out) {
  std::lock_guard<std::mutex> lock(mutex_);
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

}  // namespace bionic::gateway
