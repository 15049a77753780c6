#include <iostream>

#include <fastrtps/config.h>
#include <google/protobuf/stubs/common.h>

#include "cli/command.h"
#include "core/build_info.h"

namespace bionic::cli {

void RegisterVersionCommand(CLI::App& app, CommandContext& context) {
  CLI::App* sub = app.add_subcommand("version", "Print the version and the library versions");
  sub->callback([&context] {
    std::cout << "bionic " << kBionicVersion << "\n"
              << "Fast DDS " << FASTRTPS_VERSION_STR << "\n"
              << "protobuf " << google::protobuf::internal::VersionString(GOOGLE_PROTOBUF_VERSION)
              << "\n";
    context.exit_code = 0;
  });
}

}  // namespace bionic::cli
