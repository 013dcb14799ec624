// The VAL II programs adept-sim executes, parsed into statements and expressions.
//
// The executed subset (docs/val2.md, "What adept-sim executes") is what the emitted plan program
// and the behaviour library use, and nothing else: an instruction or function outside it is an
// error naming the program, the line and the word, as the controller would refuse to run it.
// Parsing is separate from running so that a syntax error stops a program before it moves.
//
// Names (variables, locations, programs) compare without regard to case, as VAL II's do; they
// are kept lower-cased. Line numbers are program lines: the .PROGRAM header is line 1.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "link/module.h"

namespace somaplan::val2 {

// Where a program stops: the program, its line, and what was wrong.
class ProgramError : public std::runtime_error {
 public:
  ProgramError(std::string program, int line, const std::string& what)
      : std::runtime_error("program " + program + ", line " + std::to_string(line) + ": " + what),
        program_(std::move(program)),
        line_(line) {}
  const std::string& program() const { return program_; }
  int line() const { return line_; }

 private:
  std::string program_;
  int line_;
};

// An expression: real arithmetic and comparisons, location functions and the compound ':'.
struct Expr {
  enum class Kind {
    number,    // value
    name,      // text: a variable, parameter or location
    unary,     // op ('-' or 'N' for NOT), args[0]
    binary,    // op: + - * / < > L(<=) G(>=) = (==) # (<>) & (AND) | (OR) ':' (compound)
    function,  // text: TRANS RX RY RZ SHIFT (SHIFT: args loc, x, y, z)
  };
  Kind kind = Kind::number;
  double value = 0;
  std::string text;
  char op = 0;
  std::vector<Expr> args;
};

struct Statement {
  enum class Kind {
    call,      // target: program; args
    set,       // target = args[0] (a location)
    assign,    // target = args[0] (a real)
    for_loop,  // FOR target = args[0] TO args[1] [STEP args[2]]; body
    if_then,   // IF args[0] THEN body [ELSE orelse] END
    motion,    // word: APPRO APPROS MOVE MOVES DEPART DEPARTS; args
    hand,      // word: OPENI CLOSEI RELAX
    speed,     // SPEED args[0] (accepted; the simulation has no timing)
  };
  Kind kind = Kind::call;
  int line = 0;
  std::string text;  // as written, for traces and errors
  std::string word;
  std::string target;
  std::vector<Expr> args;
  std::vector<Statement> body, orelse;
};

struct Program {
  std::string name;  // lower-cased
  std::vector<std::string> params;
  std::vector<Statement> body;
};

// Parses one program (header parameters and body lines as link::Program keeps them). Throws
// ProgramError for anything outside the subset or malformed.
Program parse_program(const link::Program& source);

// Every program of a module's text (either file form). Throws InputError (unreadable module)
// or ProgramError.
std::vector<Program> parse_programs(const std::string& module_text);

std::string lower(std::string s);

}  // namespace somaplan::val2
