// The somaplan command-line tool: one function per subcommand, each in its own file.
//
// Contract shared by all subcommands: args excludes the program and subcommand names; results go
// to stdout, messages about bad input to stderr; the return value is the exit status (0 success,
// 1 no result, 2 bad input or usage). Input errors are somaplan::InputError, printed as what().
#pragma once

#include <string>
#include <vector>

namespace somaplan::cli {

using Args = std::vector<std::string>;

int solve_command(const Args& args);    // solve_cmd.cc
int plan_command(const Args& args);     // plan_cmd.cc
int census_command(const Args& args);   // census_cmd.cc
int check_command(const Args& args);    // check_cmd.cc
int figures_command(const Args& args);  // figures_cmd.cc: list the shipped library
int val2_command(const Args& args);     // val2_cmd.cc: plan JSON -> VAL II
int advise_command(const Args& args);   // advise_cmd.cc: a layout that makes a figure buildable

}  // namespace somaplan::cli
