#pragma once
// Sub-command registry of the `interpose` tool. A command file defines
//   static const interpose::cli::Registration reg{"eval reach", "summary", &run};
// where run(args) gets the arguments after the command words and returns the
// process exit code. Arguments are parsed with Boost.Program_options.

#include <string>
#include <vector>

namespace interpose::cli {

using CommandFn = int (*)(const std::vector<std::string>& args);

struct Command {
  std::string words;    // "eval reach": one or more space-separated words
  std::string summary;  // one line for `interpose help`
  CommandFn run;
};

std::vector<Command>& commands();

struct Registration {
  Registration(std::string words, std::string summary, CommandFn run) {
    commands().push_back({std::move(words), std::move(summary), run});
  }
};

}  // namespace interpose::cli
