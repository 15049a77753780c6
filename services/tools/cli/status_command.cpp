// `bionic status`: the services heard on the DDS domain, from their heartbeats. With --kind or
// --instance it is a health check: exit 0 when a fresh heartbeat of that service arrives.
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/command.h"
#include "cli/dds_flags.h"
#include "cli/parse.h"
#include "core/clock.h"
#include "launcher/service_probe.h"

namespace bionic::cli {

void RegisterStatusCommand(CLI::App& app, CommandContext& context) {
  auto flags = std::make_shared<DdsFlags>();
  auto options = std::make_shared<launcher::ServiceProbeOptions>();
  CLI::App* sub = app.add_subcommand(
      "status", "The services running on the DDS domain, from their heartbeats (a health check)");
  AddDdsFlags(sub, flags.get());
  sub->add_option(
      "--kind", options->kind,
      "Only this kind of service: kriging, planner or recorder; exit 1 if none answers");
  sub->add_option("--instance", options->instance,
                  "Only the instance with this --id (kriging-0, planner, …); exit 1 if it does not "
                  "answer");
  sub->add_option("--wait", options->wait_s, "Seconds to listen")->capture_default_str();
  sub->add_option("--max-age", options->max_age_s,
                  "Seconds after which a service's last heartbeat no longer counts")
      ->capture_default_str();
  sub->callback([flags, options, &context] {
    StatusOr<dds::DdsOptions> dds_options = ResolveDds(*flags, "status");
    if (!dds_options.ok()) {
      context.exit_code = ReportStatus("status", dds_options.status());
      return;
    }
    auto participant = dds::Participant::Create(*dds_options);
    if (!participant.ok()) {
      context.exit_code = ReportStatus("status", participant.status());
      return;
    }
    auto seen = launcher::ProbeServices(**participant, *options);
    if (!seen.ok()) {
      context.exit_code = ReportStatus("status", seen.status());
      return;
    }
    const int64_t now = NowUnixMs();
    for (const launcher::ServiceSeen& s : *seen) {
      char age[32];
      std::snprintf(age, sizeof age, "%.1f s ago", (now - s.stamp_unix_ms) / 1000.0);
      std::cout << s.service_id << "  " << s.kind << "  " << age << "  sessions "
                << s.sessions.size();
      // Which kriging instance serves which session: after a takeover or a hand-back this is
      // where to look. Long lists stay a count.
      if (!s.sessions.empty() && s.sessions.size() <= 8) {
        std::string ids;
        for (const std::string& id : s.sessions) ids += (ids.empty() ? "" : ",") + id;
        std::cout << " (" << ids << ")";
      }
      for (const auto& [name, value] : s.counters) std::cout << "  " << name << "=" << value;
      std::cout << "\n";
    }
    if (seen->empty()) {
      std::string what = options->instance.empty() ? "" : options->instance + " ";
      what += options->kind.empty() ? "service" : options->kind;
      std::cerr << "bionic status: no " << what << " heard on DDS domain " << dds_options->domain_id
                << " within " << options->wait_s << " s\n";
      context.exit_code = 1;
      return;
    }
    context.exit_code = 0;
  });
}

}  // namespace bionic::cli
