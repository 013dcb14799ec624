// The interpreter on its own: VAL II's semantics as docs/val2.md states them, against a robot
// that records what it is told.
#include <gtest/gtest.h>

#include <cmath>

#include "adept_sim/val2/interpreter.h"
#include "adept_sim/val2/program.h"

namespace somaplan::val2 {
namespace {

struct Recorder : Robot {
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  std::vector<std::string> log;
  std::vector<Eigen::Isometry3d> targets;
  Eigen::Isometry3d tool() const override { return at; }
  void move(const std::string& word, const Eigen::Isometry3d& t, bool, const Site& site) override {
    log.push_back(word + "@" + site.program + ":" + std::to_string(site.line));
    targets.push_back(t);
    at = t;
  }
  void hand(const std::string& word, const Site&) override { log.push_back(word); }
};

std::vector<Program> programs(const std::string& text) {
  return parse_programs(text);
}

TEST(Val2Interpreter, ParametersAreReferencesAndSetReachesTheCaller) {
  Recorder robot;
  Interpreter in(
      programs(".PROGRAM main()\n  x = 2\n  CALL twice(x, y.out)\n  CALL twice(x+1, z)\n.END\n"
               ".PROGRAM twice(a, b)\n  b = 2*a\n  a = 0\n.END\n"),
      robot);
  in.run("main");
  EXPECT_EQ(in.find("x")->real, 0) << "a bare name is passed by reference";
  EXPECT_EQ(in.find("y.out")->real, 4);
  EXPECT_EQ(in.find("z")->real, 2) << "x+1 is evaluated first (x is 0 by then)";
}

TEST(Val2Interpreter, ForLoopsOverRealBoundsAndIfThenElse) {
  Recorder robot;
  Interpreter in(
      programs(".PROGRAM main()\n  n = 0\n  FOR k = -1.5+0.5 TO 1.5-0.5\n    n = n+1\n"
               "  END\n  IF n <> 3 THEN\n    bad = 1\n  ELSE\n    good = 1\n  END\n.END\n"),
      robot);
  in.run("main");
  EXPECT_EQ(in.find("n")->real, 3);
  EXPECT_EQ(in.find("k")->real, 2) << "the loop variable steps past the end";
  EXPECT_EQ(in.find("bad"), nullptr);
  EXPECT_EQ(in.find("good")->real, 1);
}

TEST(Val2Interpreter, LocationsComposeInTheToolFrameAndShiftInTheBaseFrame) {
  Recorder robot;
  Interpreter in(
      programs(".PROGRAM main()\n  SET a = TRANS(10, 0, 0):RZ(90):TRANS(5, 0, 0)\n"
               "  SET b = SHIFT(a BY 0, 0, 7):RX(180)\n  APPRO b, 3\n  DEPARTS 4\n.END\n"),
      robot);
  in.run("main");
  const Eigen::Vector3d a = in.find("a")->location.translation();
  EXPECT_NEAR(a.x(), 10, 1e-9);
  EXPECT_NEAR(a.y(), 5, 1e-9) << "TRANS after RZ(90) moves along the turned x (base y)";
  const Eigen::Isometry3d b = in.find("b")->location;
  EXPECT_NEAR(b.translation().z(), 7, 1e-9);
  ASSERT_EQ(robot.targets.size(), 2u);
  // b's tool Z points down (RX(180)): APPRO 3 stops 3 above it, DEPARTS 4 goes 4 further up.
  EXPECT_NEAR(robot.targets[0].translation().z(), 10, 1e-9);
  EXPECT_NEAR(robot.targets[1].translation().z(), 14, 1e-9);
  EXPECT_EQ(robot.log[0], "APPRO@main:4");
  EXPECT_EQ(robot.log[1], "DEPARTS@main:5");
}

// Each error names the program, the line and what.
void expect_error(const std::string& text, const std::string& program, int line,
                  const std::string& what) {
  try {
    Recorder robot;
    Interpreter in(programs(text), robot);
    in.run("main");
    ADD_FAILURE() << "no error for: " << text;
  } catch (const ProgramError& e) {
    EXPECT_EQ(e.program(), program) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(Val2Interpreter, ErrorsNameProgramLineAndWhat) {
  expect_error(
      ".PROGRAM main()\n  CALL sub()\n.END\n.PROGRAM sub()\n  x = 1\n  MOVES nowhere\n.END\n",
      "sub", 3, "undefined variable or location nowhere");
  expect_error(".PROGRAM main()\n  TYPE \"hello\"\n.END\n", "main", 2, "unexpected character");
  expect_error(".PROGRAM main()\n  WAIT 1\n.END\n", "main", 2,
               "instruction WAIT is not in the executed subset");
  expect_error(".PROGRAM main()\n  SET a = INVERSE(b)\n.END\n", "main", 2,
               "function INVERSE is not in the executed subset");
  expect_error(".PROGRAM main()\n  SET a = TRANS(1, 2)\n.END\n", "main", 2,
               "TRANS takes 3 arguments here, not 2");
  expect_error(".PROGRAM main()\n  CALL sub(1, 2)\n.END\n.PROGRAM sub(a)\n.END\n", "main", 2,
               "sub takes 1 arguments, not 2");
  expect_error(".PROGRAM main()\n  CALL gone()\n.END\n", "main", 2, "no program named gone");
  expect_error(".PROGRAM main()\n  x = TRANS(1, 2, 3)\n.END\n", "main", 2,
               "a location is assigned with SET");
  expect_error(".PROGRAM main()\n  SET a = TRANS(1, 2, 3)\n  x = a+1\n.END\n", "main", 3,
               "must be a real value, not a location");
  expect_error(".PROGRAM main()\n  FOR i = 1 TO 3\n  x = 1\n.END\n", "main", 2, "FOR without END");
  expect_error(".PROGRAM main()\n  CALL main()\n.END\n", "main", 2, "calls nested deeper than");
}

TEST(Val2Interpreter, ARunawayLoopStops) {
  Recorder robot;
  Limits limits;
  limits.max_statements = 1000;
  Interpreter in(programs(".PROGRAM main()\n  FOR i = 1 TO 1e9\n    x = i\n  END\n.END\n"), robot,
                 limits);
  EXPECT_THROW(in.run("main"), ProgramError);
}

}  // namespace
}  // namespace somaplan::val2
