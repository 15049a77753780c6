#include "launcher/supervisor.h"

#include <csignal>

namespace bionic::launcher {

void Supervisor::Add(ChildSpec spec) { children_.push_back({std::move(spec), nullptr, {}}); }

Status Supervisor::Start(Child* child) {
  child->process =
      std::make_unique<Subprocess>(child->spec.argv, child->spec.env, child->spec.log_path);
  child->started = std::chrono::steady_clock::now();
  if (!child->process->started()) {
    return Status::Unavailable("could not start " + child->spec.name + " (" +
                               child->spec.argv.front() + ")");
  }
  return Status::Ok();
}

Status Supervisor::StartAll() {
  for (Child& child : children_) BIONIC_RETURN_IF_ERROR(Start(&child));
  return Status::Ok();
}

std::vector<std::string> Supervisor::Poll(std::chrono::milliseconds backoff) {
  std::vector<std::string> events;
  for (Child& child : children_) {
    if (!child.process || child.process->running()) continue;
    const int code = child.process->Wait(std::chrono::milliseconds(0));
    if (!child.spec.restart) {
      if (child.process->started()) {
        events.push_back(child.spec.name + " exited with status " + std::to_string(code));
      }
      child.process.reset();
      continue;
    }
    if (std::chrono::steady_clock::now() - child.started < backoff) continue;
    events.push_back(child.spec.name + " exited with status " + std::to_string(code) +
                     "; restarting");
    ++restarts_;
    const Status s = Start(&child);
    if (!s.ok()) events.push_back(s.ToString());
  }
  return events;
}

void Supervisor::StopAll(std::chrono::milliseconds grace) {
  for (Child& child : children_) {
    if (child.process && child.process->running()) kill(child.process->pid(), SIGTERM);
  }
  for (Child& child : children_) {
    if (child.process) child.process->Stop(SIGTERM, grace);
  }
}

void Supervisor::Stop(const std::string& name, std::chrono::milliseconds grace) {
  for (Child& child : children_) {
    if (child.spec.name != name) continue;
    child.spec.restart = false;
    if (child.process) child.process->Stop(SIGTERM, grace);
  }
}

size_t Supervisor::running() {
  size_t n = 0;
  for (const Child& child : children_) n += child.process && child.process->running();
  return n;
}

}  // namespace bionic::launcher
