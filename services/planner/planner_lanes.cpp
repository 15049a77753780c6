#include "planner/planner_lanes.h"

#include <chrono>
#include <utility>

#include "core/log.h"
#include "core/mutex.h"
#include "core/thread_priority.h"

namespace bionic::planner {

// One session's PlannerSessions and the work waiting for it. The service's thread posts work
// and takes goals; the lane's thread (with `background`) alone touches `sessions_` in between,
// and leaves a snapshot of its figures after each piece of work.
class PlannerLanes::Lane {
 public:
  Lane(const PlannerSessionsOptions& options, bool background, std::function<void()> wake)
      : sessions_(options), wake_(std::move(wake)) {
    if (background) thread_ = std::thread([this] { Loop(/*lowered=*/false); });
  }

  ~Lane() {
    if (!thread_.joinable()) return;
    {
      MutexLock lock(&mutex_);
      stop_ = true;
    }
    changed_.SignalAll();
    thread_.join();
    // Only thread_ starts it, so it is known by now.
    if (lowered_thread_.joinable()) lowered_thread_.join();
  }

  // `map_version` > 0: the work answers that map, and is passed over if a newer one is posted
  // before it runs.
  void Post(Work work, uint64_t map_version) {
    if (!thread_.joinable()) {
      Run(work);
      return;
    }
    {
      MutexLock lock(&mutex_);
      queue_.push_back({std::move(work), map_version});
      if (map_version > newest_map_posted_) newest_map_posted_ = map_version;
    }
    changed_.SignalAll();
  }

  // Until the work posted so far is done.
  void Drain() {
    MutexLock lock(&mutex_);
    changed_.Wait(lock, [&]() REQUIRES(mutex_) { return queue_.empty() && !busy_; });
  }

  void TakeGoals(std::vector<msg::GoalAssignment>* into) {
    MutexLock lock(&mutex_);
    for (msg::GoalAssignment& g : goals_) into->push_back(std::move(g));
    goals_.clear();
  }

  struct Snapshot {
    std::vector<std::string> sessions;
    std::map<std::string, uint64_t> counters;
    std::string detail;
    std::map<std::string, std::vector<AgentView>> agents;
  };
  Snapshot snapshot() const {
    MutexLock lock(&mutex_);
    return snapshot_;
  }

  // Requires Drain(): nothing runs on the lane.
  PlannerSessions& sessions() { return sessions_; }

 private:
  struct Queued {
    Work run;
    uint64_t map_version = 0;
  };

  // Both threads run this: the work of a light session on the first, of a heavy one on the
  // lowered one, one piece at a time and in order.
  void Loop(bool lowered) {
    if (lowered) LowerThisThreadPriority(kHeavySessionNice);
    for (;;) {
      Queued work;
      bool plan = false;  // the work plans for a map (not one passed over)
      {
        MutexLock lock(&mutex_);
        const auto mine = [&]() REQUIRES(mutex_) {
          return !queue_.empty() && !busy_ && work_.heavy() == lowered;
        };
        changed_.Wait(
            lock, [&]() REQUIRES(mutex_) { return mine() || (stop_ && queue_.empty() && !busy_); });
        if (!mine()) return;  // stopping, and everything handed over is done
        work = std::move(queue_.front());
        queue_.pop_front();
        busy_ = true;
        // A newer map of the session waits behind this one: it answers every agent's newest
        // reading, this one's included.
        if (work.map_version > 0 && work.map_version < newest_map_posted_) {
          ++maps_passed_over_;
          work.run = [](PlannerSessions&) { return std::vector<msg::GoalAssignment>{}; };
        } else {
          plan = work.map_version > 0;
        }
      }
      const auto began = std::chrono::steady_clock::now();
      Run(work.run);
      const auto ended = std::chrono::steady_clock::now();
      {
        MutexLock lock(&mutex_);
        busy_ = false;
        // HeavyWork's rules, told only by the plans: the small work between them (an agent's
        // state) says nothing of the session's load, and their pauses are from plan to plan.
        work_.Record(ended - began, began - last_plan_ended_, /*telling=*/plan);
        if (plan) last_plan_ended_ = ended;
        if (work_.heavy() && !lowered_thread_.joinable()) {
          lowered_thread_ = std::thread([this] { Loop(/*lowered=*/true); });
        }
      }
      changed_.SignalAll();
    }
  }

  void Run(const Work& work) {
    std::vector<msg::GoalAssignment> made = work(sessions_);
    Snapshot snap;
    snap.sessions = sessions_.sessions();
    snap.counters = sessions_.StatusCounters();
    {
      MutexLock lock(&mutex_);
      if (maps_passed_over_ > 0) snap.counters["maps_passed_over"] = maps_passed_over_;
    }
    snap.detail = sessions_.LiveAgentsDetail();
    for (const std::string& id : snap.sessions) snap.agents[id] = sessions_.Agents(id);
    {
      MutexLock lock(&mutex_);
      for (msg::GoalAssignment& g : made) goals_.push_back(std::move(g));
      snapshot_ = std::move(snap);
    }
    if (!made.empty() && thread_.joinable() && wake_) wake_();
  }

  PlannerSessions sessions_;
  std::function<void()> wake_;
  mutable Mutex mutex_;
  CondVar changed_;
  std::deque<Queued> queue_ GUARDED_BY(mutex_);
  uint64_t newest_map_posted_ GUARDED_BY(mutex_) = 0;
  uint64_t maps_passed_over_ GUARDED_BY(mutex_) = 0;
  bool busy_ GUARDED_BY(mutex_) = false;
  HeavyWork work_ GUARDED_BY(mutex_);
  std::chrono::steady_clock::time_point last_plan_ended_ GUARDED_BY(mutex_);
  bool stop_ GUARDED_BY(mutex_) = false;
  std::vector<msg::GoalAssignment> goals_ GUARDED_BY(mutex_);
  Snapshot snapshot_ GUARDED_BY(mutex_);
  std::thread thread_;  // last: it starts once the members above exist
  // Started by thread_ (under mutex_) once the session is heavy; joined after thread_.
  std::thread lowered_thread_;
};

PlannerLanes::PlannerLanes(const PlannerSessionsOptions& options, bool background,
                           std::function<void()> wake)
    : options_(options),
      background_(background),
      wake_(std::move(wake)),
      unknown_(std::make_unique<Lane>(options, /*background=*/false, nullptr)) {}

PlannerLanes::~PlannerLanes() = default;

PlannerLanes::Lane* PlannerLanes::LaneOf(const std::string& session_id) const {
  auto found = lanes_.find(session_id);
  return found == lanes_.end() ? unknown_.get() : found->second.get();
}

void PlannerLanes::Post(const std::string& session_id, Work work, uint64_t map_version) {
  LaneOf(session_id)->Post(std::move(work), map_version);
}

void PlannerLanes::OnConfig(const msg::SessionConfig& config) {
  std::unique_ptr<Lane>& lane = lanes_[config.session_id()];
  if (!lane) lane = std::make_unique<Lane>(options_, background_, wake_);
  lane->Post(
      [config](PlannerSessions& s) {
        if (const Status st = s.OnConfig(config); !st.ok()) BIONIC_LOG(Warning) << st.ToString();
        return std::vector<msg::GoalAssignment>{};
      },
      0);
}

void PlannerLanes::OnAgentState(const msg::AgentState& state, int64_t now_ms) {
  Post(state.session_id(),
       [state, now_ms](PlannerSessions& s) { return s.OnAgentState(state, now_ms); });
}

void PlannerLanes::OnAgentGone(const std::string& session_id, const std::string& agent_id) {
  Post(session_id, [session_id, agent_id](PlannerSessions& s) {
    s.OnAgentGone(session_id, agent_id);
    return std::vector<msg::GoalAssignment>{};
  });
}

void PlannerLanes::OnMap(msg::MapEstimate map, int64_t now_ms) {
  const std::string session_id = map.session_id();
  const uint64_t version = map.version();
  auto shared = std::make_shared<const msg::MapEstimate>(std::move(map));
  Post(
      session_id, [shared, now_ms](PlannerSessions& s) { return s.OnMap(*shared, now_ms); },
      version);
}

void PlannerLanes::OnGoalSeen(const msg::GoalAssignment& goal) {
  Post(goal.session_id(), [goal](PlannerSessions& s) {
    s.OnGoalSeen(goal);
    return std::vector<msg::GoalAssignment>{};
  });
}

void PlannerLanes::ExpireSilent(int64_t now_ms) {
  // The service calls this every turn; a lane's thread needs it a few times a second at most.
  if (background_ && now_ms - last_expiry_ms_ < kExpiryPeriodMs) return;
  last_expiry_ms_ = now_ms;
  for (auto& [id, lane] : lanes_) {
    lane->Post(
        [now_ms](PlannerSessions& s) {
          for (const std::string& gone : s.ExpireSilent(now_ms))
            BIONIC_LOG(Info) << "agent " << gone << " went silent and left the partition";
          return std::vector<msg::GoalAssignment>{};
        },
        0);
  }
}

std::vector<std::string> PlannerLanes::Forget(const std::string& session_id) {
  auto found = lanes_.find(session_id);
  if (found == lanes_.end()) return unknown_->sessions().Forget(session_id);
  found->second->Drain();
  std::vector<msg::GoalAssignment> late;
  found->second->TakeGoals(&late);  // for a session that has left DDS: not sent
  std::vector<std::string> agents = found->second->sessions().Forget(session_id);
  // The heartbeat's counters keep counting what the session's lane did.
  for (const auto& [name, value] : found->second->snapshot().counters) {
    if (name != "live_agents") retired_counters_[name] += value;
  }
  lanes_.erase(found);
  return agents;
}

std::vector<msg::GoalAssignment> PlannerLanes::TakeGoals() {
  std::vector<msg::GoalAssignment> goals;
  unknown_->TakeGoals(&goals);
  for (auto& [id, lane] : lanes_) lane->TakeGoals(&goals);
  return goals;
}

void PlannerLanes::Drain() {
  for (auto& [id, lane] : lanes_) lane->Drain();
}

std::vector<std::string> PlannerLanes::sessions() const {
  std::vector<std::string> out;
  for (const auto& [id, lane] : lanes_) {
    for (std::string& s : lane->snapshot().sessions) out.push_back(std::move(s));
  }
  return out;
}

std::map<std::string, uint64_t> PlannerLanes::StatusCounters() const {
  std::map<std::string, uint64_t> sum = unknown_->snapshot().counters;
  for (const auto& [name, value] : retired_counters_) sum[name] += value;
  for (const auto& [id, lane] : lanes_) {
    for (const auto& [name, value] : lane->snapshot().counters) sum[name] += value;
  }
  return sum;
}

std::string PlannerLanes::LiveAgentsDetail() const {
  std::string detail;
  for (const auto& [id, lane] : lanes_) {
    const std::string d = lane->snapshot().detail;
    if (!d.empty()) detail += (detail.empty() ? "" : " ") + d;
  }
  return detail;
}

std::vector<AgentView> PlannerLanes::Agents(const std::string& session_id) const {
  auto found = lanes_.find(session_id);
  if (found == lanes_.end()) return {};
  Lane::Snapshot snap = found->second->snapshot();
  auto agents = snap.agents.find(session_id);
  return agents == snap.agents.end() ? std::vector<AgentView>{} : agents->second;
}

}  // namespace bionic::planner
