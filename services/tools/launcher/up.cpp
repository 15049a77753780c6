#include "launcher/up.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/data_dir.h"
#include "core/env.h"
#include "core/options_check.h"
#include "core/shutdown.h"
#include "core/subprocess.h"
#include "launcher/supervisor.h"

namespace bionic::launcher {
namespace {

// The dashboard's link, once the gateway has written the key: in the fragment, which the
// browser never sends, so the key is in no request line or log.
bool PrintDashboardLink(const std::string& key_path, int http_port, std::ostream& out) {
  std::ifstream in(key_path);
  std::string key;
  if (!std::getline(in, key) || key.size() < 32) return false;
  out << "  dashboard (this laptop only; the link holds this start's key):\n"
      << "    http://127.0.0.1:" << http_port << "/#laptop=" << key << "\n"
      << std::flush;
  return true;
}

}  // namespace

Status RunUp(const UpOptions& options, std::ostream& out) {
  if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);
  InstallShutdownHandlers();
  const std::string store = options.store_path.empty() ? DefaultStorePath() : options.store_path;
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(store).parent_path(), ec);
  StatusOr<int> env_domain = GetEnvInt("BIONIC_DOMAIN_ID", 0, 0, 232);
  if (!env_domain.ok()) return env_domain.status();
  const int domain = options.domain_id >= 0 ? options.domain_id : *env_domain;
  std::vector<std::string> env = {"BIONIC_DOMAIN_ID=" + std::to_string(domain)};
  if (options.localhost_only) env.push_back("BIONIC_DDS_LOCALHOST=1");
  const std::string exe = options.executable.empty() ? SelfExecutable() : options.executable;

  // `bionic [--config FILE] <command>`: the file's [command] section applies to each child.
  const auto command = [&](const std::string& name) {
    std::vector<std::string> argv = {exe};
    if (!options.config_file.empty()) argv.insert(argv.end(), {"--config", options.config_file});
    argv.push_back(name);
    return argv;
  };
  const auto with = [](std::vector<std::string> argv, const std::vector<std::string>& more) {
    argv.insert(argv.end(), more.begin(), more.end());
    return argv;
  };
  Supervisor supervisor;
  supervisor.Add({"recorder", with(command("recorder"), {"--store", store}), env, ""});
  supervisor.Add({"kriging", command("kriging"), env, ""});
  supervisor.Add({"planner", command("planner"), env, ""});
  if (options.gateway) {
    std::vector<std::string> args =
        with(command("gateway"), {"--https-port", std::to_string(options.https_port), "--http-port",
                                  std::to_string(options.http_port)});
    if (!options.gateway_data_dir.empty()) {
      args.push_back("--data-dir");
      args.push_back(options.gateway_data_dir);
    }
    if (!options.public_host.empty()) {
      args.push_back("--public-host");
      args.push_back(options.public_host);
    }
    if (options.kriging_memory_mib > 0) {
      args.push_back("--kriging-memory-mib");
      args.push_back(std::to_string(options.kriging_memory_mib));
    }
    supervisor.Add({"gateway", args, env, ""});
  }
  for (const std::string& spec : options.extra) {
    ChildSpec child;
    const size_t colon = spec.find(':');
    child.name = spec.substr(0, colon);
    child.argv = command(child.name);
    if (colon != std::string::npos) {
      std::string rest = spec.substr(colon + 1);
      size_t start = 0;
      while (start <= rest.size()) {
        const size_t comma = rest.find(',', start);
        child.argv.push_back(rest.substr(start, comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
    }
    child.env = env;
    supervisor.Add(child);
  }
  // A new laptop key for each start (the gateway makes it): a dashboard link from an earlier
  // start, in a browser's history or a terminal's scroll-back, no longer opens the admin.
  const std::string key_path = LaptopKeyPath(
      options.gateway_data_dir.empty() ? DefaultGatewayDir() : options.gateway_data_dir);
  if (options.gateway && std::filesystem::remove(key_path, ec) && !ec) {
    out << "bionic up: a new laptop key replaces the last start's\n";
  }
  out << "bionic up: recorder, kriging, planner" << (options.gateway ? ", gateway" : "")
      << " on DDS domain " << domain << (options.localhost_only ? " (loopback)" : "")
      << "\n  store " << store
      << (options.gateway
              ? "\n  phones https://<this laptop>:" + std::to_string(options.https_port) + "/app/"
              : "")
      << "\n  Ctrl-C stops them\n"
      << std::flush;
  BIONIC_RETURN_IF_ERROR(supervisor.StartAll());
  const auto start = std::chrono::steady_clock::now();
  bool linked = !options.gateway;
  while (!ShutdownRequested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    for (const std::string& event : supervisor.Poll()) out << "  [" << event << "]\n" << std::flush;
    if (!linked) linked = PrintDashboardLink(key_path, options.http_port, out);
    if (options.duration_s > 0 && std::chrono::steady_clock::now() - start >=
                                      std::chrono::duration<double>(options.duration_s)) {
      break;
    }
  }
  out << "stopping the services…\n";
  supervisor.StopAll();
  return Status::Ok();
}

bool UpOptions::IsValid(std::string* error) const {
  return OptionsCheck("UpOptions", error)
      .Range("domain_id", domain_id, -1, 232)
      .Range("https_port", https_port, 0, 65535)
      .Range("http_port", http_port, 0, 65535)
      .AtLeast("duration_s", duration_s, 0)
      .ok();
}

}  // namespace bionic::launcher
