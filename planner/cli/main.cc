// somaplan: plan robotic assemblies of polycube puzzles. See README.md.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "commands.h"
#include "somaplan/core/errors.h"
#include "somaplan/version.h"

namespace {

struct Command {
  const char* name;
  int (*run)(const somaplan::cli::Args&);
  const char* summary;
};

constexpr Command kCommands[] = {
    {"solve", somaplan::cli::solve_command, "find how the parts fill a shape"},
    {"plan", somaplan::cli::plan_command, "plan a robot assembly (and emit VAL II)"},
    {"census", somaplan::cli::census_command, "run every solution through every stage"},
    {"check", somaplan::cli::check_command, "replay a plan JSON against RULES.md"},
    {"figures", somaplan::cli::figures_command, "list the shipped shapes and part sets"},
    {"val2", somaplan::cli::val2_command, "translate a plan JSON into a VAL II program"},
    {"advise", somaplan::cli::advise_command, "a layout of the parts that makes a figure buildable"},
};

void usage(std::FILE* out) {
  std::fprintf(out, "usage: somaplan COMMAND [options]\n\ncommands:\n");
  for (const Command& c : kCommands) std::fprintf(out, "  %-8s %s\n", c.name, c.summary);
  std::fprintf(out,
               "\n'somaplan COMMAND --help' describes a command's options;"
               " 'somaplan --version' the version.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    usage(stdout);
    return 0;
  }
  if (name == "--version") {
    std::printf("somaplan %s\n", somaplan::kVersionLine);
    return 0;
  }
  for (const Command& c : kCommands) {
    if (name != c.name) continue;
    somaplan::cli::Args args(argv + 2, argv + argc);
    try {
      return c.run(args);
    } catch (const somaplan::InputError& e) {
      std::fprintf(stderr, "somaplan %s: %s\n", c.name, e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "somaplan %s: internal error: %s\n", c.name, e.what());
      return 3;
    }
  }
  std::fprintf(stderr, "somaplan: unknown command '%s'\n", name.c_str());
  usage(stderr);
  return 2;
}
