// Reading VAL II back: the proof that what the robot would run is what was checked.
//
// Two layers:
// - parse_val2 reads the emitted subset of VAL II: programs (.PROGRAM name(params) ... .END, in
//   module form with form feeds and a closing SUB, or as plain text), comments, and statements
//   (kept as their keyword and text). Calls and settings are then parsed strictly: CALL
//   name(args) with numeric (2, -0.5), scaled (2*gap), name (centre, drop) and transformation
//   (b1.get:RZ(-90), RZ(90):RY(-90)) arguments.
// - plan_from_val2 replays the plan program's calls on the presented cells and rebuilds the
//   step sequence: every cell set it returns (table poses, final cells, displaced cells) is
//   computed from the program's rolls, tilts and offsets, never copied from a plan. What the
//   program cannot say, the caller gives as a Val2Header: the target, the part set, the robot's
//   other settings and the presentations (which part, presented how, at each taught location).
//   The settings sinit sets (cubit, pad, grip depth, spring-out, drop) are read from sinit.
//
// Every error is an InputError (code "val2_syntax" for the text, "val2_plan" for a program
// that does not describe a plan) whose where() is "line N".
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "somaplan/geometry/parts.h"
#include "somaplan/plan/plan.h"
#include "somaplan/geometry/robot.h"
#include "somaplan/assemble/wrist.h"

namespace somaplan {

// --- The text ---------------------------------------------------------------------------------

struct Val2Statement {
  int line = 0;
  std::string keyword;  // upper-cased first word: "CALL", "SET", "MOVES", ...; "=" for name = ...
  std::string text;     // the statement as written, trailing comment removed, trimmed
};

struct Val2Program {
  int line = 0;  // of its .PROGRAM line
  std::string name;
  std::vector<std::string> params;
  std::vector<Val2Statement> body;  // comments dropped
};

struct Val2Module {
  std::vector<Val2Program> programs;
  bool module_form = false;  // programs ended by form feeds, the file by SUB
  const Val2Program* find(std::string_view name) const;  // nullptr when absent
};

Val2Module parse_val2(std::string_view text);

// One argument of a call, or the right side of a setting.
struct Val2Value {
  enum class Kind { number, scaled, name, transform };
  Kind kind = Kind::number;
  double number = 0;  // number: the value; scaled: the factor of factor*name
  std::string name;   // name: the name; scaled: the variable; transform: the base ("" for none)
  // transform: the relative rotations in order, axis 'Z' or 'Y', degrees
  std::vector<std::pair<char, double>> turns;
};

struct Val2Call {
  int line = 0;
  std::string program;
  std::vector<Val2Value> args;
};

// Strict parse of a CALL statement's text ("CALL zput(b1.put:RZ(-90), 0)").
Val2Call parse_call(const Val2Statement& statement);
// Strict parse of a value ("2*gap", "b1.get:RZ(0)", "-1.5"); line is for errors.
Val2Value parse_value(std::string_view text, int line);

// --- The plan ---------------------------------------------------------------------------------

// What the program cannot carry.
struct Val2Header {
  Shape target;
  PartSet parts;
  RobotSettings robot;  // the settings sinit does not set (wrist range, limits, ...)
  Layout layout;        // the presentations: part, taught location, presented cells
};

// The header of a plan: its target, parts, robot and the presentations its steps state.
Val2Header val2_header(const Plan& plan);

struct Val2Reading {
  Plan plan;        // stats: manipulations and pushes counted, solution_index 0
  WristPlan wrist;  // the rolls the program commands
};

// Reads the module and rebuilds the plan program's step sequence (program: its name).
Val2Reading plan_from_val2(std::string_view text, const Val2Header& header,
                           const std::string& program = "plan");

}  // namespace somaplan
