// The VAL II monitor/editor model and the .V2 module reader, without any link.
#include <gtest/gtest.h>

#include "adept_sim/monitor.h"
#include "link/dialogue.h"
#include "link/module.h"
#include "somaplan/core/errors.h"

namespace {

using somaplan::adept_sim::Monitor;
using somaplan::adept_sim::MonitorOptions;
using somaplan::adept_sim::ProgramStore;
namespace lk = somaplan::link;

TEST(Dialogue, EditorPromptRoundTrips) {
  EXPECT_EQ(lk::editor_prompt(1), "  1? ");
  EXPECT_EQ(lk::editor_prompt(123), "123? ");
  EXPECT_EQ(lk::parse_editor_prompt("  7? "), 7);
  EXPECT_FALSE(lk::parse_editor_prompt("  7?"));
  EXPECT_FALSE(lk::parse_editor_prompt(". "));
  EXPECT_FALSE(lk::parse_editor_prompt("x 7? "));
  EXPECT_TRUE(lk::is_error_line("*Unknown command*"));
  EXPECT_FALSE(lk::is_error_line("CALL zput(b1.put)"));
}

TEST(Monitor, EditStoresEveryLineAndListpShowsIt) {
  ProgramStore store;
  Monitor m(store, {});
  EXPECT_EQ(m.line("EDIT foo"), ".PROGRAM foo()\r\n  1? ");
  EXPECT_TRUE(m.in_editor());
  EXPECT_EQ(m.line(".PROGRAM foo(a, b)"), "  2? ");
  EXPECT_EQ(m.line("  CALL bar(a)"), "  3? ");
  // Stored as typed, at once: an interrupted edit leaves what was typed.
  ASSERT_TRUE(store.get("FOO"));
  EXPECT_EQ(store.get("foo")->body, std::vector<std::string>{"  CALL bar(a)"});
  EXPECT_EQ(m.line("E"), ". ");
  EXPECT_FALSE(m.in_editor());
  EXPECT_EQ(m.line("listp foo"), ".PROGRAM foo(a, b)\r\n  CALL bar(a)\r\n.END\r\n. ");
}

TEST(Monitor, HeaderMustNameTheEditedProgram) {
  ProgramStore store;
  Monitor m(store, {});
  m.line("EDIT foo");
  EXPECT_EQ(m.line(".PROGRAM bar()"), std::string(lk::msg::kNameMismatch) + "\r\n  1? ");
}

TEST(Monitor, ErrorsForUnknownCommandsAndPrograms) {
  ProgramStore store;
  store.put({"plan", "", {"CALL sinit()"}});
  store.put({"other", "", {}});
  Monitor m(store, {});
  EXPECT_EQ(m.line("FROBNICATE"), "*Unknown command*\r\n. ");
  EXPECT_EQ(m.line("LISTP nothere"), "*Undefined program or variable name*\r\n. ");
  EXPECT_EQ(m.line("DELETE nothere"), "*Undefined program or variable name*\r\n. ");
  EXPECT_EQ(m.line("RENAME plan = other"), "*Program already exists*\r\n. ");
  EXPECT_EQ(m.line("RENAME x = nothere"), "*Undefined program or variable name*\r\n. ");
  EXPECT_EQ(m.line("EDIT 9lives"), "*Invalid program name*\r\n. ");
  EXPECT_EQ(m.line("EDIT"), "*Missing argument*\r\n. ");
  EXPECT_EQ(m.line(""), ". ");
  EXPECT_EQ(m.line("DIRECTORY"), "other\r\nplan\r\n. ");
}

TEST(Monitor, RenameAndDeleteMoveThePrograms) {
  ProgramStore store;
  store.put({"t_plan", "", {"CALL sinit()"}});
  Monitor m(store, {});
  EXPECT_EQ(m.line("RENAME plan = t_plan"), ". ");
  EXPECT_EQ(m.line("LISTP plan"), ".PROGRAM plan()\r\nCALL sinit()\r\n.END\r\n. ");
  EXPECT_FALSE(store.exists("t_plan"));
  EXPECT_EQ(m.line("DELETE plan"), ". ");
  EXPECT_TRUE(store.names().empty());
}

TEST(Monitor, RefusedCommandAndMissingExecutor) {
  ProgramStore store;
  store.put({"plan", "", {}});
  MonitorOptions o;
  o.refuse = {"RENAME"};
  Monitor m(store, o);
  EXPECT_EQ(m.line("RENAME a = plan"), "*Illegal monitor command*\r\n. ");
  EXPECT_NE(m.line("EXECUTE plan").find("*Execution unavailable"), std::string::npos);
}

TEST(Module, SplitsProgramsAndIgnoresFormFeedsAndSub) {
  const std::string text =
      ".PROGRAM plan()\n  CALL sinit()\n\n  CALL zput(b1.put:RZ(0))\n.END\n\f"
      ".PROGRAM sinit()\n  gap = 0.125\n.END\n\f\x1a";
  std::vector<lk::Program> p = lk::parse_module(text);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].name, "plan");
  EXPECT_EQ(p[0].body,
            (std::vector<std::string>{"  CALL sinit()", "", "  CALL zput(b1.put:RZ(0))"}));
  EXPECT_EQ(p[1].name, "sinit");
  EXPECT_EQ(lk::parse_module(lk::module_text(p))[1].body, p[1].body);
}

TEST(Module, ErrorsNameTheLine) {
  auto error_of = [](const std::string& text) {
    try {
      lk::parse_module(text);
    } catch (const somaplan::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of(".PROGRAM a()\nx\n"), "line 3: program 'a' has no .END");
  EXPECT_EQ(error_of("CALL a()\n"),
            "line 1: 'CALL a()' is outside any program (expected .PROGRAM)");
  EXPECT_EQ(error_of(".PROGRAM a()\n.PROGRAM b()\n"),
            "line 2: .PROGRAM inside program 'a' (missing .END)");
  EXPECT_EQ(error_of(".PROGRAM a()\n.END\n.PROGRAM A()\n.END\n"),
            "line 3: program 'A' defined twice");
  EXPECT_EQ(error_of(".PROGRAM a\n.END\n"),
            "line 1: malformed program header '.PROGRAM a' (expected .PROGRAM name(...))");
  EXPECT_EQ(error_of("; nothing\n"), "the module holds no program");
}

}  // namespace
