// `interpose`: the project's command-line tool. Dispatches on the longest
// registered command that matches the leading words.
#include <algorithm>
#include <iostream>
#include <sstream>

#include "command.h"

namespace interpose::cli {

std::vector<Command>& commands() {
  static std::vector<Command> registry;
  return registry;
}

}  // namespace interpose::cli

namespace {

std::vector<std::string> split_words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

void print_help() {
  auto list = interpose::cli::commands();
  std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.words < b.words; });
  std::cout << "usage: interpose COMMAND [options]   (COMMAND --help for its options)\n\ncommands:\n";
  for (const auto& c : list) std::cout << "  " << c.words << std::string(c.words.size() < 22 ? 22 - c.words.size() : 1, ' ') << c.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    print_help();
    return args.empty() ? 2 : 0;
  }
  const interpose::cli::Command* best = nullptr;
  std::size_t best_words = 0;
  for (const auto& c : interpose::cli::commands()) {
    const auto words = split_words(c.words);
    if (words.size() > args.size() || words.size() <= best_words) continue;
    if (std::equal(words.begin(), words.end(), args.begin())) best = &c, best_words = words.size();
  }
  if (best == nullptr) {
    std::cerr << "interpose: unknown command '" << args[0] << "'\n\n";
    print_help();
    return 2;
  }
  try {
    return best->run(std::vector<std::string>(args.begin() + static_cast<long>(best_words), args.end()));
  } catch (const std::exception& e) {
    std::cerr << "interpose " << best->words << ": " << e.what() << "\n";
    return 1;
  }
}
