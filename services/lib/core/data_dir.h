// Where the session store lives by default: $BIONIC_DATA_DIR, else
// $XDG_DATA_HOME/bionic-swarm, else ~/.local/share/bionic-swarm (README, Quick start).
#pragma once

#include <string>

namespace bionic {

std::string DefaultDataDir();
std::string DefaultStorePath();   // DefaultDataDir()/store.sqlite
std::string DefaultGatewayDir();  // DefaultDataDir()/gateway
// The gateway's laptop key in its data folder (gateway/secrets.h): `bionic up` removes it at
// start, the gateway makes a new one, and `bionic up` prints the dashboard link that holds it.
std::string LaptopKeyPath(const std::string& gateway_dir);

// The installed files beside an executable at PREFIX/bin: PREFIX/share/bionic-swarm/RELATIVE
// (the web app, the DDS profiles) when it exists, else empty (a build tree, where the caller
// falls back to the source tree).
std::string InstalledDataPath(const std::string& executable, const std::string& relative);

}  // namespace bionic
