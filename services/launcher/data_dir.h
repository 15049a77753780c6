// Where the session store lives by default: $BIONIC_DATA_DIR, else
// $XDG_DATA_HOME/bionic-swarm, else ~/.local/share/bionic-swarm (README, Quick start).
#pragma once

#include <string>

namespace bionic::launcher {

std::string DefaultDataDir();
std::string DefaultStorePath();  // DefaultDataDir()/store.sqlite

}  // namespace bionic::launcher
