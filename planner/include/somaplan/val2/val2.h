// The VAL II program: a plan translated into calls of the on-line behaviour library.
//
// docs/val2.md defines the program exactly: its layout, each behaviour's parameters (units,
// frames) and the wrist model. The emitter says nothing the plan and its wrist plan do not:
// every number it writes is a cell offset, a pad count, an extent in cubits or a roll/tilt in
// degrees, and the robot settings appear once, in the generated body of sinit. The program
// names only taught locations (the steps' presentation locations, table, centre, park) and the
// variables the program itself sets (bN.get, bN.put, the settings).
//
// Output forms:
// - module: the plan program then the library, each program ended by a form feed, the file
//   ended by SUB (0x1a), as Adept's disk storage format does (load it as one .V2 file);
// - text: the same programs separated by blank lines, no control characters.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "somaplan/plan/plan.h"
#include "somaplan/geometry/robot.h"
#include "somaplan/assemble/wrist.h"

namespace somaplan {

struct Val2Options {
  std::string program = "plan";  // the plan program's name (.PROGRAM plan())
};

// The plan program alone, with wrist's rolls (wrist must come from resolve_wrist(plan, robot)
// or pass check_wrist). Throws std::logic_error when wrist does not match the plan's steps, and
// InputError (code "val2_name", where "steps[i].location") when a step's location cannot be a
// VAL II name (a letter, then letters, digits or '_', at most 11; not table, centre, park, a
// setting or a library program).
std::string emit_plan_program(const Plan& plan, const WristPlan& wrist,
                              const Val2Options& options = {});

// sinit with its body generated from the robot settings (and the departure clearance, from the
// plan's parts): the one place each setting's value appears.
std::string emit_sinit(const Plan& plan, const RobotSettings& robot);

// The behaviour library's programs other than sinit, as written (val2_behaviours.cc), each ending
// with ".END\n".
std::string_view val2_behaviours();

// The names of the library's programs, sinit first (the ones the plan program may CALL, and the
// helpers they call).
const std::vector<std::string>& val2_library_programs();

// Plan program, sinit and library in one file, module or text form.
std::string emit_val2(const Plan& plan, const WristPlan& wrist, const RobotSettings& robot,
                      bool module, const Val2Options& options = {});

// Resolves the wrist (resolve_wrist) and emits. Throws InputError (code "wrist_range") naming
// the step and motion when no roll choice fits robot's wrist range.
std::string val2_for_plan(const Plan& plan, const RobotSettings& robot, bool module,
                          const Val2Options& options = {});

// val2_for_plan written to path (binary, exactly the bytes). Throws InputError as above, and
// InputError (code "io") when the file cannot be written.
void write_val2_file(const Plan& plan, const RobotSettings& robot, const std::string& path,
                     bool module, const Val2Options& options = {});

}  // namespace somaplan
