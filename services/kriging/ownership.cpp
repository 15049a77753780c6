#include "kriging/ownership.h"

#include <algorithm>

namespace bionic::kriging {
namespace {

// splitmix64's finaliser: FNV-1a alone leaves ids that differ in their last characters
// ("kriging-1", "kriging-2") with correlated scores.
uint64_t Mix(uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace

bool OwnershipOptions::IsValid(std::string* error) const {
  if (instance_id.empty()) {
    *error = "OwnershipOptions.instance_id must not be empty";
    return false;
  }
  if (takeover_after_ms < 0) {
    *error = "OwnershipOptions.takeover_after_ms must be ≥ 0 (0: never take over)";
    return false;
  }
  if (rejoin_hold_ms < 0) {
    *error = "OwnershipOptions.rejoin_hold_ms must be ≥ 0";
    return false;
  }
  return true;
}

SessionOwnership::SessionOwnership(const OwnershipOptions& options) : options_(options) {}

std::string SessionOwnership::InstanceOf(const std::string& service_id) {
  const size_t at = service_id.rfind('@');
  return at == std::string::npos ? service_id : service_id.substr(0, at);
}

uint64_t SessionOwnership::Score(const std::string& instance_id, const std::string& session_id) {
  uint64_t hash = 14695981039346656037ull;
  auto add = [&hash](unsigned char c) {
    hash ^= c;
    hash *= 1099511628211ull;
  };
  for (unsigned char c : instance_id) add(c);
  add(0);  // "ab"+"c" and "a"+"bc" must differ
  for (unsigned char c : session_id) add(c);
  return Mix(hash);
}

namespace {
// Higher score wins; equal scores (practically never) go to the smaller id, so that every
// instance still agrees.
bool Beats(const std::string& a, const std::string& b, const std::string& session_id) {
  const uint64_t sa = SessionOwnership::Score(a, session_id);
  const uint64_t sb = SessionOwnership::Score(b, session_id);
  return sa != sb ? sa > sb : a < b;
}
}  // namespace

bool SessionOwnership::Live(const Peer& peer, int64_t now_ms) const {
  return options_.takeover_after_ms == 0 || now_ms - peer.heard_ms < options_.takeover_after_ms;
}

bool SessionOwnership::Isolated(int64_t now_ms) const {
  // Never having heard anyone is not being cut off: it is a system with one kriging instance
  // (and nothing to take over).
  return options_.takeover_after_ms > 0 && last_other_heard_ms_ >= 0 &&
         now_ms - last_other_heard_ms_ >= options_.takeover_after_ms / 2;
}

void SessionOwnership::OnHeartbeat(const msg::ServiceStatus& status, int64_t now_ms) {
  const std::string instance = InstanceOf(status.service_id());
  // Our own heartbeat, or an earlier incarnation of this instance whose last heartbeat is
  // still on the network: neither is a peer.
  if (instance == options_.instance_id && status.kind() == "kriging") return;
  if (Isolated(now_ms)) hold_until_ms_ = now_ms + options_.rejoin_hold_ms;
  last_other_heard_ms_ = now_ms;
  if (status.kind() != "kriging") return;
  // A restarted peer has a new service id; its previous incarnation is gone.
  for (auto it = peers_.begin(); it != peers_.end();) {
    const bool replaced = it->first != status.service_id() && it->second.instance_id == instance;
    it = replaced ? peers_.erase(it) : std::next(it);
  }
  Peer& peer = peers_[status.service_id()];
  peer.instance_id = instance;
  peer.heard_ms = now_ms;
  peer.sessions.clear();
  for (const msg::SessionClaim& c : status.claims()) {
    PeerSession& s = peer.sessions[c.session_id()];
    s.owned = c.owned();
    s.map_version = c.map_version();
    s.measurement_count = c.measurement_count();
  }
}

std::vector<std::string> SessionOwnership::LivePeers(int64_t now_ms) const {
  std::vector<std::string> out;
  for (const auto& [id, peer] : peers_) {
    if (Live(peer, now_ms)) out.push_back(peer.instance_id);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string SessionOwnership::OwnerOf(const std::string& session_id, int64_t now_ms) const {
  std::string best = options_.instance_id;
  for (const auto& [id, peer] : peers_) {
    if (Live(peer, now_ms) && Beats(peer.instance_id, best, session_id)) best = peer.instance_id;
  }
  return best;
}

const SessionOwnership::Peer* SessionOwnership::Claimant(const std::string& session_id,
                                                         int64_t now_ms) const {
  const Peer* best = nullptr;
  for (const auto& [id, peer] : peers_) {
    if (!Live(peer, now_ms)) continue;
    auto s = peer.sessions.find(session_id);
    if (s == peer.sessions.end() || !s->second.owned) continue;
    if (best == nullptr || Beats(peer.instance_id, best->instance_id, session_id)) best = &peer;
  }
  return best;
}

SessionOwnership::Step SessionOwnership::Decide(const std::vector<std::string>& known,
                                                const std::set<std::string>& owned,
                                                int64_t now_ms) {
  Step step;
  // Cut off from everyone, the peers only look dead: taking their sessions would make a
  // second publisher for each, seen by nobody now and by everyone at reconnection.
  if (Isolated(now_ms)) return step;
  const bool holding = now_ms < hold_until_ms_;
  for (const std::string& session : known) {
    const std::string owner = OwnerOf(session, now_ms);
    const Peer* claimant = Claimant(session, now_ms);
    if (owned.count(session)) {
      // Both claim it after a partition healed: the one the rule prefers keeps it.
      const bool outranked =
          claimant != nullptr && Beats(claimant->instance_id, options_.instance_id, session);
      if (owner != options_.instance_id || outranked) step.release.push_back(session);
    } else if (!holding && owner == options_.instance_id && claimant == nullptr) {
      step.acquire.push_back(session);
    }
  }
  return step;
}

bool SessionOwnership::MayPublish(const std::string& session_id, int64_t now_ms) {
  // Cut off, or reconnecting: the readings missed arrive before the peers' heartbeats do, and
  // a map made from them now could overlap with the instance that took the session over.
  return !Isolated(now_ms) && now_ms >= hold_until_ms_ && Claimant(session_id, now_ms) == nullptr;
}

void SessionOwnership::Floors(const std::string& session_id, uint64_t* version,
                              uint32_t* count) const {
  *version = 0;
  *count = 0;
  for (const auto& [id, peer] : peers_) {
    auto s = peer.sessions.find(session_id);
    if (s == peer.sessions.end()) continue;
    *version = std::max(*version, s->second.map_version);
    *count = std::max(*count, s->second.measurement_count);
  }
}

}  // namespace bionic::kriging
