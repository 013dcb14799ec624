// The somaplan command-line tool: one subcommand per file.
//
// Each subcommand has one small options struct, filled by CLI11 (the only option parser of the
// project's binaries): NAME_command(cmd) declares the options on its CLI11 subcommand and returns
// the function that runs the command once main.cc has parsed the command line. So an option is
// named, described and range-checked in one place, and --help is generated from it.
//
// Contract shared by all subcommands: results go to stdout, messages about bad input to stderr;
// the return value is the exit status (0 success, 1 no result, 2 bad input or usage, 3 internal).
// Input errors are somaplan::InputError, printed as what(); usage errors are CLI11's, printed by
// main.cc. Every file argument may be '-' for standard input.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace somaplan::cli {

using Run = std::function<int()>;

Run solve_command(CLI::App& cmd);    // solve_cmd.cc
Run plan_command(CLI::App& cmd);     // plan_cmd.cc
Run census_command(CLI::App& cmd);   // census_cmd.cc
Run check_command(CLI::App& cmd);    // check_cmd.cc
Run figures_command(CLI::App& cmd);  // figures_cmd.cc: list the shipped library
Run val2_command(CLI::App& cmd);     // val2_cmd.cc: plan JSON -> VAL II
Run advise_command(CLI::App& cmd);   // advise_cmd.cc: a layout that makes a figure buildable

}  // namespace somaplan::cli
