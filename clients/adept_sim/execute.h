// EXECUTE: what the robot does with a stored program. The program runs, statement by statement,
// on the simulated work cell (world/run.h: the VAL II interpreter, the tables, the parts, the
// gripper, swept collision checks); the terminal then shows the assembled shape layer by layer or
// the first fault (program, line, what), as the robot's terminal would print an error that stops
// a program. As a second, separate check the program's calls are read back into plan steps
// (val2_parse.h) and replayed in the plan checker's world (check.h).
#pragma once

#include <string>
#include <vector>

#include "adept_sim/store.h"
#include "somaplan/geometry/robot.h"
#include "somaplan/plan/plan.h"

namespace somaplan::adept_sim {

// The terminal lines for a replay of plan: "step N: part placed" for every step that obeys the
// rules, then on success "Assembled: C cubies in L layers", "z = 0" and that layer's rows in
// the layered text format (far row first), ..., "Program completed"; on the first broken rule
// "*rule ...: step N (part): ...*" and "Program stopped at step N".
std::vector<std::string> replay_report(const Plan& plan);

// The cells of the assemblage after every step of plan (union of the final cells).
Cells assembled_cells(const Plan& plan);

// Whether this build can run programs (the VAL II parser was available).
bool can_execute();

// What the robot's world holds: the parts, where each is presented, the robot's settings (the
// ones sinit does not set). It does not know the intended assembly: the program's zvpaticube
// gives the assemblage's extent, and the shape built is what the terminal reports.
struct WorkCell {
  PartSet parts;
  Layout layout;
  RobotSettings robot;
  std::string locations_text, locations_file;  // taught locations over the defaults (--locations)
};

// The Executor of monitor.h: run the stored program (name; every other stored program is there to
// be called: the behaviour library) on the simulated work cell. A program that does not read as a
// plan prints "*Program error: ...*"; a fault, "*program P, line N (...): what*".
std::vector<std::string> execute_stored(const ProgramStore& store, const std::string& name,
                                        const WorkCell& cell);

}  // namespace somaplan::adept_sim
