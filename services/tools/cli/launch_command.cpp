// `bionic demo` and `bionic up`: the launchers.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/command.h"
#include "cli/parse.h"
#include "launcher/demo.h"
#include "launcher/up.h"

namespace bionic::cli {

void RegisterLaunchCommands(CLI::App& app, CommandContext& context) {
  {
    auto options = std::make_shared<launcher::DemoOptions>();
    CLI::App* sub = app.add_subcommand(
        "demo", "The whole system locally with simulated agents, with live progress");
    sub->add_option("--agents", options->agents, "Simulated agents")->capture_default_str();
    sub->add_option("--seed", options->seed, "Seed of the simulated field and agents")
        ->capture_default_str();
    sub->add_option("--duration", options->duration_s, "Seconds to run (0: until Ctrl-C)")
        ->capture_default_str();
    sub->add_option("--time-scale", options->time_scale, "Simulated seconds per wall second")
        ->capture_default_str();
    sub->add_option("--start", options->start,
                    "Where the simulated people start: centre, spread, edges or random")
        ->capture_default_str();
    sub->add_option("--strategy", options->strategy, search::StrategyNameList())
        ->capture_default_str();
    sub->add_option("--store", options->store_path, "SQLite store (default: the data directory)");
    sub->add_option("--domain", options->domain_id, "DDS domain (default: a private one)");
    sub->callback([options, &context] {
      context.exit_code = ReportStatus("demo", launcher::RunDemo(*options, std::cout));
    });
  }
  {
    auto options = std::make_shared<launcher::UpOptions>();
    CLI::App* sub =
        app.add_subcommand("up", "The services for a real field session (no simulated agents)");
    sub->add_option("--store", options->store_path, "SQLite store (default: the data directory)");
    sub->add_option("--domain", options->domain_id, "DDS domain (default: BIONIC_DOMAIN_ID or 0)");
    sub->add_flag("--localhost", options->localhost_only, "Keep DDS traffic on this host");
    sub->add_option("--port,--https-port", options->https_port,
                    "The gateway's HTTPS port, on every interface")
        ->capture_default_str();
    sub->add_option("--http-port", options->http_port,
                    "The gateway's plain HTTP port, on 127.0.0.1 only")
        ->capture_default_str();
    sub->add_option(
        "--gateway-data-dir", options->gateway_data_dir,
        "The gateway's certificate, tokens and journal (default: the data directory's gateway/)");
    sub->add_option("--public-host", options->public_host,
                    "Host name or address phones use in join links (default: the first LAN "
                    "address)");
    sub->add_option("--kriging-memory-mib", options->kriging_memory_mib,
                    "The kriging service's memory budget that sessions are admitted against "
                    "(default: the gateway's, 4096)");
    auto no_gateway = std::make_shared<bool>(false);
    sub->add_flag("--no-gateway", *no_gateway, "Only the DDS services");
    sub->add_option("--duration", options->duration_s, "Seconds to run (0: until Ctrl-C)")
        ->capture_default_str();
    sub->callback([options, no_gateway, &app, &context] {
      options->gateway = !*no_gateway;
      // The services read their own sections of the same file.
      if (const CLI::Option* config = app.get_config_ptr(); config != nullptr && config->count()) {
        options->config_file = std::filesystem::absolute(config->as<std::string>()).string();
      }
      context.exit_code = ReportStatus("up", launcher::RunUp(*options, std::cout));
    });
  }
}

}  // namespace bionic::cli
