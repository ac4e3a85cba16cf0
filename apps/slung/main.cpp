// The `slung` program: dispatches to the registered sub-commands (see command.hpp).
#include "command.hpp"

#include <exception>
#include <filesystem>
#include <iostream>

namespace slung::app {

std::vector<CommandSpec>& commands() {
  static std::vector<CommandSpec> registry;
  return registry;
}

bool registerCommand(CommandSpec spec) {
  commands().push_back(std::move(spec));
  return true;
}

std::string executablePath() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : p.string();
}

}  // namespace slung::app

int main(int argc, char** argv) {
  using namespace slung::app;
  CLI::App app{"slung: MPC for a multirotor carrying a cable-suspended payload"};
  app.require_subcommand(0, 1);
  std::vector<CLI::App*> subs;
  std::vector<RunFn> runs;
  for (auto& spec : commands()) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.summary);
    subs.push_back(sub);
    runs.push_back(spec.configure(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (std::size_t i = 0; i < subs.size(); ++i) {
      if (subs[i]->parsed()) return runs[i]();
    }
    // No sub-command: run the default job with its default options.
    int best = -1;
    std::size_t pick = 0;
    for (std::size_t i = 0; i < commands().size(); ++i) {
      if (commands()[i].default_priority > best) {
        best = commands()[i].default_priority;
        pick = i;
      }
    }
    if (best < 0) {
      std::cout << app.help();
      return 0;
    }
    return runs[pick]();
  } catch (const std::exception& e) {
    std::cerr << "slung: error: " << e.what() << "\n";
    return 1;
  }
}
