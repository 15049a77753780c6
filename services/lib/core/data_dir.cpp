#include "core/data_dir.h"

#include <filesystem>

#include "core/env.h"

namespace bionic {

std::string DefaultDataDir() {
  const std::string explicit_dir = GetEnvString("BIONIC_DATA_DIR", "");
  if (!explicit_dir.empty()) return explicit_dir;
  const std::string xdg = GetEnvString("XDG_DATA_HOME", "");
  if (!xdg.empty()) return xdg + "/bionic-swarm";
  return GetEnvString("HOME", "/tmp") + "/.local/share/bionic-swarm";
}

std::string DefaultStorePath() { return DefaultDataDir() + "/store.sqlite"; }

std::string DefaultGatewayDir() { return DefaultDataDir() + "/gateway"; }

std::string LaptopKeyPath(const std::string& gateway_dir) { return gateway_dir + "/laptop.key"; }

std::string InstalledDataPath(const std::string& executable, const std::string& relative) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path path =
      fs::path(executable).parent_path().parent_path() / "share" / "bionic-swarm" / relative;
  return fs::exists(path, ec) ? path.lexically_normal().string() : std::string();
}

}  // namespace bionic
