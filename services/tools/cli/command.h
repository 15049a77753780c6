// Subcommands of the `bionic` executable. Each lives in its own file and registers itself
// with CLI11; the callback it installs returns the process exit code through `exit_code`.
#pragma once

#include <CLI/CLI.hpp>

namespace bionic::cli {

// Where a subcommand stores its exit status (0 = success).
struct CommandContext {
  int exit_code = 0;
};

// One registration function per subcommand (see the *_command.cpp files).
void RegisterLaunchCommands(CLI::App& app, CommandContext& context);
void RegisterServiceCommands(CLI::App& app, CommandContext& context);
void RegisterStoreCommands(CLI::App& app, CommandContext& context);
void RegisterBenchCommand(CLI::App& app, CommandContext& context);
void RegisterGatewayCommand(CLI::App& app, CommandContext& context);
void RegisterKrigeCommand(CLI::App& app, CommandContext& context);
void RegisterStudyCommand(CLI::App& app, CommandContext& context);
void RegisterStatusCommand(CLI::App& app, CommandContext& context);
void RegisterTopicsCommand(CLI::App& app, CommandContext& context);
void RegisterVersionCommand(CLI::App& app, CommandContext& context);

}  // namespace bionic::cli
