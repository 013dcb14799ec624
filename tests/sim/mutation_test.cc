// The behaviour library and the emitted program, mutated the ways a bug would change them: each
// mutant must stop with the fault the mutation causes, while the unmutated program runs clean.
// One table row per mutation (issue 11's list).
#include <gtest/gtest.h>

#include <functional>
#include <regex>

#include "sim_support.h"

namespace somaplan {
namespace {

using testing::simulate;

// text with the first `from` replaced; fails the test when absent.
std::string replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "mutation site not found: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The first zmanip call's first non-zero tilt RY(b) becomes RY(-b).
std::string flip_a_tilt(const std::string& text) {
  std::smatch m;
  const std::regex zmanip(R"(CALL zmanip\([^\n]*)");
  std::string out = text;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), zmanip);
       it != std::sregex_iterator(); ++it) {
    std::string line = it->str();
    std::smatch ry;
    const std::regex tilt(R"(RY\((-?)(90)\))");
    if (std::regex_search(line, ry, tilt)) {
      const std::string flipped = "RY(" + std::string(ry[1].length() ? "" : "-") + "90)";
      line.replace(static_cast<size_t>(ry.position(0)), static_cast<size_t>(ry.length(0)), flipped);
      return replace(out, it->str(), line);
    }
  }
  ADD_FAILURE() << "no tilted zmanip in the program";
  return out;
}

// The placing blocks of steps i and j swapped (the plan program's order of parts).
std::string swap_blocks(const std::string& text, const Plan& plan, size_t i, size_t j) {
  auto block = [&](size_t k) {
    const std::string head = "; ----- The placing of " + plan.steps[k].part + " -----\n";
    const size_t a = text.find(head);
    const size_t b = text.find(";\n;\n", a);
    EXPECT_NE(a, std::string::npos);
    return text.substr(a, b - a);
  };
  const std::string bi = block(i), bj = block(j);
  std::string out = replace(text, bi, "@@I@@");
  out = replace(out, bj, bi);
  return replace(out, "@@I@@", bj);
}

// A later step resting on an earlier one: reversing those two leaves the later part unsupported.
std::pair<size_t, size_t> supporting_pair(const Plan& plan) {
  for (size_t j = 1; j < plan.steps.size(); ++j)
    for (size_t i = 0; i < j; ++i)
      for (const Cell& c : plan.steps[j].final_cells)
        for (const Cell& d : plan.steps[i].final_cells)
          if (c.z > 0 && d == Cell{c.x, c.y, c.z - 1}) return {i, j};
  return {0, 1};
}

struct Mutation {
  std::string name;
  std::function<std::string(const std::string&, const Plan&)> mutate;
  std::string expect;         // a substring of the fault
  bool displace_one = false;  // run with the first step's part displaced inside the envelope
};

std::vector<Mutation> mutations() {
  return {
      {"zpcalc's TRANS with x and y swapped",
       [](const std::string& t, const Plan&) {
         return replace(t, "SET loc = base:TRANS(dy*cubit+py, dx*cubit+px,",
                        "SET loc = base:TRANS(dx*cubit+px, dy*cubit+py,");
       },
       "collides"},
      {"a tilt's sign flipped", [](const std::string& t, const Plan&) { return flip_a_tilt(t); },
       "collides"},
      {"clear shorter than the part's extent",
       [](const std::string& t, const Plan&) {
         return replace(t, "  clear = 4*cubit", "  clear = 1*cubit");
       },
       "hits"},
      {"no lift between the double grip's grasps",
       [](const std::string& t, const Plan&) {
         return replace(replace(t, "  DEPARTS depth\n", ""), "  MOVES SHIFT(loc BY 0, 0, depth)\n",
                        "");
       },
       "finger"},
      {"the pats dropped",
       [](const std::string& t, const Plan&) {
         return std::regex_replace(t, std::regex(R"(  CALL zpatget\([^\n]*\n)"), "");
       },
       "zget", true},
      {"the grip depth a cubit deeper",
       [](const std::string& t, const Plan&) {
         return replace(t, "  depth = 0.5*cubit", "  depth = 1.5*cubit");
       },
       "CLOSEI closes on two cubies"},
      {"two parts' order reversed",
       [](const std::string& t, const Plan& p) {
         const auto [i, j] = supporting_pair(p);
         return swap_blocks(t, p, i, j);
       },
       "falls"},
      {"the last part's push removed",
       [](const std::string& t, const Plan& p) {
         const std::regex push(R"((CALL zput\([^\n]*), -?1\))");
         EXPECT_TRUE(p.steps.back().push.has_value());
         return std::regex_replace(t, push, "$1, 0)");
       },
       "ell"},
  };
}

TEST(SimMutations, EachMutationIsCaughtWithItsFault) {
  const Plan plan = testing::sim_plans("cube", 1, {}).at(0);
  ASSERT_EQ(plan.steps.back().part, "ell") << "the table's last row names the cube's last part";
  const std::string module = val2_for_plan(plan, plan.robot, true);
  for (const Mutation& m : mutations()) {
    sim::RunOptions options;
    if (m.displace_one) {
      options.displacements.assign(plan.steps.size(), Eigen::Vector2d::Zero());
      options.displacements[0] = Eigen::Vector2d(0.35, 0.35);  // the tee: inside the envelope
    }
    const sim::RunResult clean = simulate(plan, module, options);
    ASSERT_TRUE(clean.ok) << m.name << ": the unmutated program must run clean: " << clean.fault;
    const std::string mutant = m.mutate(module, plan);
    ASSERT_NE(mutant, module) << m.name;
    const sim::RunResult r = simulate(plan, mutant, options);
    EXPECT_FALSE(r.ok) << m.name << ": not caught";
    EXPECT_NE(r.fault.find(m.expect), std::string::npos) << m.name << ": " << r.fault;
    EXPECT_NE(r.fault.find("program "), std::string::npos) << m.name << ": " << r.fault;
  }
}

}  // namespace
}  // namespace somaplan
