// `bionic gateway`: the HTTPS gateway for phones and the laptop dashboard.
#include <iostream>
#include <memory>

#include "cli/command.h"
#include "cli/dds_flags.h"
#include "cli/parse.h"
#include "core/log.h"
#include "core/shutdown.h"
#include "gateway/gateway_node.h"

namespace bionic::cli {

void RegisterGatewayCommand(CLI::App& app, CommandContext& context) {
  auto flags = std::make_shared<DdsFlags>();
  auto options = std::make_shared<gateway::GatewayOptions>();
  auto plain = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(
      "gateway", "Service: HTTPS API and pages for phones, plain HTTP on loopback for the laptop");
  AddDdsFlags(sub, flags.get());
  sub->add_option("--https-port,--port", options->https_port, "HTTPS port, on every interface")
      ->capture_default_str();
  sub->add_option("--http-port", options->http_port, "Plain HTTP port, on 127.0.0.1 only")
      ->capture_default_str();
  sub->add_option("--bind", options->bind_address, "Address of the HTTPS listener")
      ->capture_default_str();
  sub->add_flag("--no-https", *plain, "Serve only plain HTTP on loopback (tests, behind a proxy)");
  sub->add_option("--data-dir", options->data_dir,
                  "Certificate, tokens and reading journal (default: the data directory/gateway)");
  sub->add_option("--webapp", options->webapp_dir,
                  "Folder of the pages (default: PREFIX/share/bionic-swarm/webapp when installed, "
                  "else the source tree's)");
  sub->add_option("--admin-token", options->admin_token,
                  "Token for creating sessions from off the laptop (default: a random one)");
  sub->add_option("--public-host", options->public_host,
                  "Host name or address in join links (default: the first LAN address)");
  sub->add_option("--rate", options->rate_per_s,
                  "Requests per agent per second before 429 (bursts of twice that)")
      ->capture_default_str();
  sub->add_option("--agent-silence", options->agent_silence_s,
                  "Seconds without news after which a phone leaves the partition")
      ->capture_default_str();
  sub->add_option("--kriging-memory-mib", options->kriging_memory_mib,
                  "The kriging service's memory budget: a session is refused (429) unless the "
                  "sessions kept leave room for it at its bounds (docs/geostatistics.md)")
      ->capture_default_str();
  sub->callback([flags, options, plain, &context] {
    SetLogComponent("gateway");
    InstallShutdownHandlers();
    options->https = !*plain;
    options->rate_burst = 2.0 * options->rate_per_s;
    StatusOr<dds::DdsOptions> dds_options = ResolveDds(*flags, "gateway");
    if (!dds_options.ok()) {
      context.exit_code = ReportStatus("gateway", dds_options.status());
      return;
    }
    auto participant = dds::Participant::Create(*dds_options);
    if (!participant.ok()) {
      context.exit_code = ReportStatus("gateway", participant.status());
      return;
    }
    context.exit_code = ReportStatus(
        "gateway", gateway::RunGatewayNode(
                       **participant, *options, [] { return ShutdownRequested(); }, std::cout));
  });
}

}  // namespace bionic::cli
