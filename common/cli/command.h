#pragma once
// Sub-command registry of the `interpose` tool. A command file defines
//   static const interpose::cli::Registration reg{"eval reach", "summary", &run};
// where run(args) gets the arguments after the command words and returns the
// process exit code. Arguments are parsed with Boost.Program_options.

#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

namespace interpose::cli {

// Parses a sub-command's arguments: adds --help, binds `positional`, then
// checks required options. With --help it prints the options (their caption
// is the usage line) and returns nullopt, without checking required options;
// the command then returns 0. Parse errors throw (main reports them).
inline std::optional<boost::program_options::variables_map> parse_arguments(
    const std::vector<std::string>& args, boost::program_options::options_description& options,
    const boost::program_options::positional_options_description& positional = {}) {
  namespace po = boost::program_options;
  options.add_options()("help,h", "this help");
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(options).positional(positional).run(), vm);
  if (vm.count("help")) {
    std::cout << options << "\n";
    return std::nullopt;
  }
  po::notify(vm);
  return vm;
}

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
