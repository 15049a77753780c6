#include <iomanip>
#include <iostream>

#include "cli/command.h"
#include "dds/topics.h"

namespace bionic::cli {

void RegisterTopicsCommand(CLI::App& app, CommandContext& context) {
  CLI::App* sub = app.add_subcommand("topics", "List the DDS topics with their keys and QoS");
  sub->callback([&context] {
    for (const dds::TopicInfo& topic : dds::AllTopics()) {
      std::cout << topic.name << "\n"
                << "  key:     " << topic.key << "\n"
                << "  qos:     " << topic.qos << "\n"
                << "  writers: " << topic.writers << "\n"
                << "  readers: " << topic.readers << "\n";
    }
    context.exit_code = 0;
  });
}

}  // namespace bionic::cli
