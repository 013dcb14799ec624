// `adept-sim run MODULE.v2 ...`: execute a module's main program offline on the simulated work
// cell, with no dialogue (docs/val2.md, "Running a module"). Exit 0 when every run ends without a
// fault (and, with --expect, builds that shape up to translation), 1 with the first fault or the
// difference on stderr, 2 for a module or file it cannot read.
#pragma once

namespace somaplan::adept_sim {

int run_command(int argc, char** argv);  // argv[0] is "run"

}  // namespace somaplan::adept_sim
