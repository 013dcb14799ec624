// somaplan: plan robotic assemblies of polycube puzzles. See README.md.
//
// The command line is parsed here, once, by CLI11: each subcommand declares its options
// (commands.h) and is run after parsing. Exit 2 for bad usage (CLI11's message) or bad input
// (InputError), 3 for an internal error.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "commands.h"
#include "somaplan/core/errors.h"
#include "somaplan/version.h"

namespace {

struct Command {
  const char* name;
  somaplan::cli::Run (*declare)(CLI::App&);
  const char* summary;
};

constexpr Command kCommands[] = {
    {"solve", somaplan::cli::solve_command, "find how the parts fill a shape"},
    {"plan", somaplan::cli::plan_command, "plan a robot assembly (and emit VAL II)"},
    {"census", somaplan::cli::census_command, "run every solution through every stage"},
    {"check", somaplan::cli::check_command, "replay a plan JSON against RULES.md"},
    {"figures", somaplan::cli::figures_command, "list the shipped shapes and part sets"},
    {"val2", somaplan::cli::val2_command, "translate a plan JSON into a VAL II program"},
    {"advise", somaplan::cli::advise_command,
     "a layout of the parts that makes a figure buildable"},
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Plans robotic assemblies of polycube puzzles (README.md).", "somaplan");
  app.set_version_flag("--version", std::string("somaplan ") + somaplan::kVersionLine);
  app.require_subcommand(1);
  app.footer("'somaplan COMMAND --help' describes a command's options.");
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("somaplan: ") + e.what() + "\n(somaplan --help, somaplan COMMAND --help)\n";
  });
  std::vector<std::pair<CLI::App*, somaplan::cli::Run>> commands;
  for (const Command& c : kCommands) {
    CLI::App* sub = app.add_subcommand(c.name, c.summary);
    commands.emplace_back(sub, c.declare(*sub));
  }
  // CLI11 would only say "A subcommand is required": name the word it did not know.
  const auto known = [](const std::string& word) {
    for (const Command& c : kCommands)
      if (word == c.name) return true;
    return false;
  };
  if (argc > 1 && argv[1][0] != '-' && !known(argv[1])) {
    std::fprintf(stderr, "somaplan: unknown command '%s' (somaplan --help lists them)\n", argv[1]);
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help and --version are "errors" that exit 0
  }
  for (const auto& [sub, run] : commands) {
    if (!sub->parsed()) continue;
    try {
      return run();
    } catch (const somaplan::InputError& e) {
      std::fprintf(stderr, "somaplan %s: %s\n", sub->get_name().c_str(), e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "somaplan %s: internal error: %s\n", sub->get_name().c_str(), e.what());
      return 3;
    }
  }
  return 2;  // require_subcommand(1) makes this unreachable
}
