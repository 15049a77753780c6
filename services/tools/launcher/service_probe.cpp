#include "launcher/service_probe.h"

#include <chrono>

#include "core/clock.h"
#include "core/options_check.h"
#include "dds/wakeup.h"

namespace bionic::launcher {
namespace {

bool Matches(const msg::ServiceStatus& s, const ServiceProbeOptions& options) {
  if (!options.kind.empty() && s.kind() != options.kind) return false;
  if (options.instance.empty()) return true;
  const std::string& id = s.service_id();
  return id.size() > options.instance.size() &&
         id.compare(0, options.instance.size(), options.instance) == 0 &&
         id[options.instance.size()] == '@';
}

}  // namespace

StatusOr<std::vector<ServiceSeen>> ProbeServices(dds::Participant& participant,
                                                 const ServiceProbeOptions& options) {
  if (!(options.wait_s >= 0.0) || !(options.max_age_s > 0.0)) {
    return Status::InvalidArgument("the wait must be ≥ 0 s and the maximum age > 0 s");
  }
  auto reader = participant.CreateReader<msg::ServiceStatus>();
  if (!reader.ok()) return reader.status();
  dds::Wakeup wakeup;
  (*reader)->SetDataCallback(wakeup.Callback());
  const bool first_match_ends = !options.kind.empty() || !options.instance.empty();
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(options.wait_s));
  std::map<std::string, ServiceSeen> seen;
  for (;;) {
    for (auto& sample : (*reader)->Take()) {
      if (!sample.meta.valid_data || !Matches(sample.data, options)) continue;
      const msg::ServiceStatus& s = sample.data;
      if (NowUnixMs() - s.stamp_unix_ms() > static_cast<int64_t>(options.max_age_s * 1000.0)) {
        continue;
      }
      ServiceSeen& entry = seen[s.service_id()];
      if (s.stamp_unix_ms() < entry.stamp_unix_ms) continue;
      entry.service_id = s.service_id();
      entry.kind = s.kind();
      entry.stamp_unix_ms = s.stamp_unix_ms();
      entry.sessions.assign(s.sessions().begin(), s.sessions().end());
      entry.counters.clear();
      for (const auto& c : s.counters()) entry.counters[c.name()] = c.value();
    }
    if (first_match_ends && !seen.empty()) break;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) break;
    wakeup.Wait(std::min(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now),
                         std::chrono::milliseconds(200)));
  }
  std::vector<ServiceSeen> out;
  for (auto& [id, entry] : seen) out.push_back(std::move(entry));
  return out;
}

bool ServiceProbeOptions::IsValid(std::string* error) const {
  return OptionsCheck("ServiceProbeOptions", error)
      .Positive("wait_s", wait_s)
      .Positive("max_age_s", max_age_s)
      .ok();
}

}  // namespace bionic::launcher
