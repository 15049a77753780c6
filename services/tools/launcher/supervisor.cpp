#include "launcher/supervisor.h"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <fstream>

namespace bionic::launcher {

namespace {

// The last non-empty line of a log file (read from its last 4 KiB), or "" when there is none.
std::string LastLine(const std::string& path) {
  if (path.empty()) return "";
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return "";
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 4096);
  in.seekg(from);
  std::string tail(static_cast<size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  while (!tail.empty() && (tail.back() == '\n' || tail.back() == '\r')) tail.pop_back();
  const size_t start = tail.find_last_of('\n');
  return start == std::string::npos ? (from == 0 ? tail : "") : tail.substr(start + 1);
}

}  // namespace

void Supervisor::Add(ChildSpec spec) {
  children_.emplace_back();
  children_.back().spec = std::move(spec);
}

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

std::vector<std::string> Supervisor::Poll() {
  using Clock = std::chrono::steady_clock;
  std::vector<std::string> events;
  const auto now = Clock::now();
  for (Child& child : children_) {
    if (!child.process) continue;
    if (!child.restart_at) {
      if (child.process->running()) continue;
      const int code = child.process->Wait(std::chrono::milliseconds(0));
      std::string line = child.spec.name + " exited with status " + std::to_string(code);
      const std::string last = LastLine(child.spec.log_path);
      if (!last.empty()) line += " (" + last + ")";
      if (!child.spec.restart) {
        if (child.process->started()) events.push_back(line);
        child.process.reset();
        continue;
      }
      const bool healthy = now - child.started >= policy_.healthy_after;
      child.delay = healthy || child.delay.count() == 0
                        ? policy_.first_delay
                        : std::min(policy_.max_delay, child.delay * 2);
      child.restart_at = now + child.delay;
      char when[64];
      std::snprintf(when, sizeof when, "; restarting in %.1f s",
                    static_cast<double>(child.delay.count()) / 1000.0);
      events.push_back(line + when);
      continue;
    }
    if (now < *child.restart_at) continue;
    child.restart_at.reset();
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
    child.restart_at.reset();
    if (child.process) child.process->Stop(SIGTERM, grace);
  }
}

size_t Supervisor::running() {
  size_t n = 0;
  for (const Child& child : children_) n += child.process && child.process->running();
  return n;
}

}  // namespace bionic::launcher
