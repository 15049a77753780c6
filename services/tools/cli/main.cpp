// `bionic`: one executable for every tool and service of the project.
#include <cctype>
#include <iostream>
#include <string>

#include "cli/command.h"
#include "core/subprocess.h"

namespace {

bool HasCommand(CLI::App& app, const std::string& name) {
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    if (sub->get_name() == name) return true;
  }
  return false;
}

// CLI11 reports parse errors as multi-line text; the project's convention is one line of error
// then one line of usage, on stderr, and exit status 2.
int ReportUsageError(CLI::App& app, const CLI::ParseError& error, int argc, char** argv) {
  const std::string command = argc > 1 && HasCommand(app, argv[1]) ? argv[1] : "";
  std::string message = error.what();
  const std::string extra = "INI was not able to parse ";
  if (message.rfind(extra, 0) == 0) {
    // CLI11's words for a key of the --config file that names no option.
    const std::string key = message.substr(extra.size());
    const size_t dot = key.find('.');
    message =
        "--config: '" + key + "' is not an option" +
        (dot == std::string::npos ? std::string() : " of 'bionic " + key.substr(0, dot) + "'") +
        " (each key is a long option of its [command] section, without dashes)";
  }
  for (char& c : message) {
    if (c == '\n') c = ' ';
  }
  std::cerr << "bionic: error: " << message << "\n";
  if (command.empty()) {
    std::cerr << "usage: bionic <command> [options]   (bionic --help lists the commands)\n";
  } else {
    std::cerr << "usage: bionic " << command << " [options]   (bionic " << command
              << " --help lists them)\n";
  }
  return 2;
}

// CLI11 checks required options before unknown ones, so `krige --typo` would be reported as a
// missing --points. Naming the unknown option is more useful. Returns the option and the
// command path it was given to ("bench kriging").
std::string FirstUnknownOption(CLI::App& app, int argc, char** argv, std::string* path) {
  CLI::App* current = &app;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.empty() || arg[0] != '-') {
      if (HasCommand(*current, arg)) {
        current = current->get_subcommand(arg);
        *path += (path->empty() ? "" : " ") + arg;
      }
      continue;
    }
    if (arg.size() < 2 || std::isdigit(static_cast<unsigned char>(arg[1])) || arg[1] == '.') {
      continue;  // a negative number
    }
    arg = arg.substr(0, arg.find('='));
    // The root's own options (--config) may follow the command.
    if (current != &app && current->get_option_no_throw(arg) == nullptr &&
        app.get_option_no_throw(arg) == nullptr) {
      return arg;
    }
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  bionic::StopWhenParentDies();
  CLI::App app{
      "Bionic Swarm: people with phones and soil sensors mapping a field as a swarm.\n"
      "Run `bionic <command> --help` for a command's options.",
      "bionic"};
  app.require_subcommand(1);
  // A file of options for any command: `bionic up --config field.toml` (or before the command).
  // Its sections are the commands ([up], [gateway], [kriging], …); an option on the command line
  // wins over the file, the file over the default. A key that names no option is an error.
  // Fallthrough, set before the commands are added, lets --config follow the command.
  app.fallthrough(true);
  app.set_config("--config", "",
                 "TOML file of options, a [section] per command (deploy/bionic.toml); the "
                 "command line wins over it")
      ->check(CLI::ExistingFile);
  app.allow_config_extras(false);

  bionic::cli::CommandContext context;
  bionic::cli::RegisterLaunchCommands(app, context);
  bionic::cli::RegisterServiceCommands(app, context);
  bionic::cli::RegisterStoreCommands(app, context);
  bionic::cli::RegisterBenchCommand(app, context);
  bionic::cli::RegisterGatewayCommand(app, context);
  bionic::cli::RegisterKrigeCommand(app, context);
  bionic::cli::RegisterStudyCommand(app, context);
  bionic::cli::RegisterStatusCommand(app, context);
  bionic::cli::RegisterTopicsCommand(app, context);
  bionic::cli::RegisterVersionCommand(app, context);

  if (argc == 1) {
    std::cout << app.help();
    return 2;
  }
  const std::string first = argv[1];
  if (first[0] != '-' && !HasCommand(app, first)) {
    std::cerr << "bionic: error: unknown command '" << first << "'\n"
              << "usage: bionic <command> [options]   (bionic --help lists the commands)\n";
    return 2;
  }
  std::string path;
  const std::string unknown = FirstUnknownOption(app, argc, argv, &path);
  if (!unknown.empty()) {
    std::cerr << "bionic: error: unknown option '" << unknown << "' for '" << path << "'\n"
              << "usage: bionic " << path << " [options]   (bionic " << path
              << " --help lists them)\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    const CLI::App* target = &app;
    for (const CLI::App* sub : app.get_subcommands()) target = sub;
    std::cout << target->help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::ParseError& error) {
    return ReportUsageError(app, error, argc, argv);
  }
  return context.exit_code;
}
