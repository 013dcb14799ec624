// The advice (advise.h) against the planner it advises and against brute force over layouts.
//
// The brute force knows nothing of the advice's program: it lists every legal pose of every
// part (stable_poses and the acquisition rule, both checked here against RULES.md 3 and 6), tries
// layouts one by one with plan_assembly, the planner itself, and takes the fewest moved parts.
#include <gtest/gtest.h>

#include <functional>

#include "advise/pose_reach.h"
#include "assemble/regrasp.h"
#include "somaplan/advise/advise.h"
#include "somaplan/check/check.h"
#include "somaplan/input/io.h"
#include "somaplan/input/library.h"
#include "somaplan/plan/plan_json.h"

namespace somaplan {
namespace {

const Figure& figure(const char* name) {
  const Figure* f = find_figure(name);
  EXPECT_NE(f, nullptr) << name;
  return *f;
}

const PartSet& soma() {
  static const PartSet parts = find_puzzle("soma")->parts;
  return parts;
}

const PoseTables& soma_tables() {
  static const PoseTables t = build_pose_tables(soma(), RobotSettings{});
  return t;
}

// Whether the planner, run on the layout, finds a plan (complete: no boredom); plans checked.
bool plannable(const Shape& target, const PartSet& parts, const Layout& layout,
               const RobotSettings& robot, PlanResult* out = nullptr) {
  PlanOptions po;
  po.boredom = false;
  po.first_found = out == nullptr;
  PlanResult r = plan_assembly(target, parts, layout, robot, po, nullptr);
  for (const Plan& p : r.plans) {
    auto v = check_plan(p);
    EXPECT_FALSE(v.has_value()) << to_string(*v);
  }
  const bool ok = r.status == PlanStatus::succeeded;
  if (out) *out = std::move(r);
  return ok;
}

int moved_parts(const Layout& layout, const Layout& defaults) {
  int moved = 0;
  for (const Presentation& p : layout)
    for (const Presentation& d : defaults)
      if (p.part == d.part &&
          detail::vertical_canonical(p.cells) != detail::vertical_canonical(d.cells))
        ++moved;
  return moved;
}

// Brute force: the fewest moved parts of any layout the planner can plan, trying layouts with
// 0, 1, ... moved parts up to max_moved; -1 when none within that.
int brute_min_moved(const Shape& target, const PoseTables& t, int max_moved) {
  const int n = static_cast<int>(t.parts.size());
  for (int k = 0; k <= std::min(max_moved, n); ++k) {
    // Every choice of k parts and a non-default pose for each.
    std::vector<int> pose(n, 0);
    bool found = false;
    std::function<void(int, int)> rec = [&](int p, int left) {
      if (found) return;
      if (p == n) {
        if (left) return;
        Layout layout = t.defaults;
        for (int q = 0; q < n; ++q)
          for (Presentation& pr : layout)
            if (pr.part == t.poses[q].part) pr.cells = t.poses[q].poses[pose[q]];
        found = plannable(target, t.parts, layout, t.robot);
        return;
      }
      pose[p] = t.poses[p].default_pose;
      if (n - p > left) rec(p + 1, left);
      if (!left) return;
      for (size_t i = 0; i < t.poses[p].poses.size() && !found; ++i) {
        if (static_cast<int>(i) == t.poses[p].default_pose) continue;
        pose[p] = static_cast<int>(i);
        rec(p + 1, left - 1);
      }
      pose[p] = t.poses[p].default_pose;
    };
    rec(0, k);
    if (found) return k;
  }
  return -1;
}

AdviceOptions complete() {
  AdviceOptions o;
  o.boredom = false;
  return o;
}

TEST(Poses, EveryLegalPoseIsStableAndAcquiredByTheRule) {
  const PoseTables& t = soma_tables();
  ASSERT_EQ(t.poses.size(), 7u);
  for (size_t p = 0; p < t.poses.size(); ++p) {
    const PartPoses& pp = t.poses[p];
    EXPECT_EQ(pp.default_pose, 0);
    EXPECT_EQ(pp.poses[0], t.defaults[p].cells) << pp.part;
    EXPECT_GE(pp.poses.size(), 2u) << pp.part;
    for (size_t i = 0; i < pp.poses.size(); ++i) {
      Layout one = t.defaults;
      one[p].cells = pp.poses[i];
      EXPECT_NO_THROW(validate_layout(one, t.parts)) << pp.part << " pose " << i;
      EXPECT_EQ(pp.acquisitions[i],
                detail::allows_get(pp.poses[i]) ? Acquisition::get : Acquisition::pick);
      for (size_t j = 0; j < i; ++j)  // distinct up to a turn about the vertical
        EXPECT_NE(detail::vertical_canonical(pp.poses[i]), detail::vertical_canonical(pp.poses[j]));
    }
  }
  // The zed has no isolated up cubie in any pose (RULES.md 2): always pick.
  for (Acquisition a : t.poses[3].acquisitions) EXPECT_EQ(a, Acquisition::pick);
}

TEST(Advice, DefaultAssemblableFigureGetsTheDefaultLayoutUnchanged) {
  for (const char* name : {"cube", "bathtub"}) {
    const Advice a = advise(figure(name).shape, soma_tables(), complete(), nullptr);
    ASSERT_EQ(a.status, AdviceStatus::defaults_work) << name << ": " << a.reason;
    EXPECT_TRUE(a.moved.empty());
    ASSERT_EQ(a.layout.size(), soma_tables().defaults.size());
    for (size_t i = 0; i < a.layout.size(); ++i) {
      EXPECT_EQ(a.layout[i].part, soma_tables().defaults[i].part);
      EXPECT_EQ(a.layout[i].location, soma_tables().defaults[i].location);
      EXPECT_EQ(a.layout[i].cells, soma_tables().defaults[i].cells);  // same cells, same order
    }
  }
}

// Every figure of the library with a published solution, each advised and planned.
TEST(Advice, EveryShippedSomaFigurePlansExactlyWhereAdviceSays) {
  int advised = 0, defaults = 0, impossible = 0;
  for (const Figure& f : figures()) {
    if (f.puzzle != "soma") continue;
    const Advice a = advise(f.shape, soma_tables(), complete(), nullptr);
    ASSERT_NE(a.status, AdviceStatus::bored) << f.name;
    PlanResult r;
    const bool with_advice = plannable(f.shape, soma(), a.layout, RobotSettings{}, &r);
    const bool with_defaults = a.status == AdviceStatus::defaults_work ||
                               plannable(f.shape, soma(), soma_tables().defaults, RobotSettings{});
    EXPECT_EQ(with_defaults, a.status == AdviceStatus::defaults_work) << f.name;
    if (a.status == AdviceStatus::impossible) {
      ++impossible;
      EXPECT_FALSE(with_advice) << f.name;
      EXPECT_FALSE(a.reason.empty());
      continue;
    }
    (a.status == AdviceStatus::advised ? advised : defaults) += 1;
    ASSERT_TRUE(with_advice) << f.name << ": " << a.reason;
    EXPECT_NO_THROW(validate_layout(a.layout, soma())) << f.name;
    EXPECT_EQ(moved_parts(a.layout, soma_tables().defaults), static_cast<int>(a.moved.size()))
        << f.name;
    // The planner's best plan on the layout is at least as good as the advice's.
    EXPECT_LE(r.plans[0].stats.manipulations, a.manipulations) << f.name;
    for (const Step& s : r.plans[0].steps)  // the plan presents the parts as advised
      for (const Presentation& p : a.layout)
        if (p.part == s.part) {
          EXPECT_EQ(s.presented, p.cells) << f.name << " " << s.part;
        }
  }
  EXPECT_GT(advised, 0);  // the library has figures only advice makes buildable
  EXPECT_GT(defaults, 0);
  std::printf("soma figures: %d with defaults, %d more with advice, %d not at all\n", defaults,
              advised, impossible);
}

// Brute force agrees on a sample of shipped figures: the fewest moved parts, and yes/no.
TEST(Advice, BruteForceAgreesOnShippedFigures) {
  int compared = 0;
  for (const Figure& f : figures()) {
    if (f.puzzle != "soma") continue;
    const Advice a = advise(f.shape, soma_tables(), complete(), nullptr);
    const int advised =
        a.status == AdviceStatus::impossible ? -1 : static_cast<int>(a.moved.size());
    if (advised < 0 || advised > 1 || a.solutions_examined > 400) continue;  // keep it quick
    EXPECT_EQ(brute_min_moved(f.shape, soma_tables(), advised), advised) << f.name;
    // and nothing with fewer moved parts works
    if (advised > 0) {
      EXPECT_EQ(brute_min_moved(f.shape, soma_tables(), advised - 1), -1) << f.name;
    }
    ++compared;
  }
  EXPECT_GE(compared, 3);
  std::printf("brute force agreed on %d shipped figures\n", compared);
}

// A small puzzle where every combination of poses can be tried: yes/no and fewest moved.
PartSet small_parts(const std::vector<std::string>& texts) {
  PartSet parts;
  for (size_t i = 0; i < texts.size(); ++i) {
    Shape s = parse_shape_text(texts[i]);
    parts.push_back(Part{std::string("p") + std::to_string(i), normalize(s.cells)});
  }
  return parts;
}

// Every combination of poses, planned one by one.
int brute_all_layouts(const Shape& target, const PoseTables& t) {
  const int n = static_cast<int>(t.parts.size());
  std::vector<int> pose(n, 0);
  int best = -1;
  std::function<void(int)> rec = [&](int p) {
    if (p == n) {
      Layout layout = t.defaults;
      int moved = 0;
      for (int q = 0; q < n; ++q) {
        layout[q].cells = t.poses[q].poses[pose[q]];
        moved += pose[q] != t.poses[q].default_pose;
      }
      if ((best < 0 || moved < best) && plannable(target, t.parts, layout, t.robot)) best = moved;
      return;
    }
    for (size_t i = 0; i < t.poses[p].poses.size(); ++i) {
      pose[p] = static_cast<int>(i);
      rec(p + 1);
    }
  };
  rec(0);
  return best;
}

TEST(Advice, BruteForceOverEveryLayoutAgreesOnSmallFigures) {
  // Two tricubes and a tetracube into small boxes and towers; robots with 0, 1 and 2 regrasps.
  const PartSet parts = small_parts({"##\n#.", "###", "###\n.#."});
  int compared = 0, yes = 0, no = 0;
  for (const char* shape :
       {"#####\n#####\n", "##\n##\n\n##\n##\n\n##\n..\n", "####\n\n####\n\n##..\n",
        "###\n###\n\n###\n#..\n", "###\n##.\n\n###\n##.\n"}) {
    Shape target = parse_shape_text(shape);
    for (int m = 0; m <= 2; ++m) {
      RobotSettings robot;
      robot.max_manipulations = m;
      const PoseTables t = build_pose_tables(parts, robot);
      const Advice a = advise(target, t, complete(), nullptr);
      const int brute = brute_all_layouts(target, t);
      const int advised =
          a.status == AdviceStatus::impossible ? -1 : static_cast<int>(a.moved.size());
      EXPECT_EQ(advised, brute) << shape << " max_manipulations " << m << ": " << a.reason;
      ++compared;
      (brute >= 0 ? yes : no) += 1;
    }
  }
  EXPECT_GT(yes, 0);
  EXPECT_GT(no, 0);
  std::printf("brute force over every layout agreed on %d small cases (%d yes, %d no)\n", compared,
              yes, no);
}

TEST(Advice, ImpossibleSaysWhyInCounts) {
  // A shape the parts cannot fill: no solution.
  const PartSet parts = small_parts({"##\n#.", "###"});
  const PoseTables t = build_pose_tables(parts, RobotSettings{});
  const Advice none = advise(parse_shape_text("######\n"), t, complete(), nullptr);
  EXPECT_EQ(none.status, AdviceStatus::impossible);
  EXPECT_EQ(none.solutions, 0u);
  EXPECT_NE(none.reason.find("no solution"), std::string::npos) << none.reason;
}

}  // namespace
}  // namespace somaplan

namespace somaplan {
namespace {

// RULES.md 9: plans say where their presentations and robot came from; the checker holds a
// plan that claims the defaults to them.
TEST(PlanOrigin, DefaultsAreClaimedAndHeldToTheDefaults) {
  PlanResult r;
  ASSERT_TRUE(plannable(figure("cube").shape, soma(), soma_tables().defaults, RobotSettings{}, &r));
  Plan plan = r.plans[0];
  EXPECT_EQ(plan.origin.presentations, Origin::defaults);
  EXPECT_EQ(plan.origin.robot, Origin::defaults);
  EXPECT_EQ(plan_from_json(plan_to_json(plan)).origin.presentations, Origin::defaults);

  // The same plan with one part presented in another legal pose, still claiming the defaults.
  Plan moved = plan;
  for (Step& s : moved.steps)
    if (s.part == "zed") s.presented = soma_tables().poses[3].poses[1];
  auto v = check_plan(moved);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->rule, "9 default presentations") << to_string(*v);
  // A location swapped: also not the defaults.
  Plan swapped = plan;
  std::swap(swapped.steps[0].location, swapped.steps[1].location);
  v = check_plan(swapped);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->rule, "9 default presentations") << to_string(*v);
  // A robot with a third manipulation allowed, claiming the default robot.
  Plan robot = plan;
  robot.robot.max_manipulations = 3;
  v = check_plan(robot);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->rule, "9 default robot") << to_string(*v);
  robot.origin.robot = Origin::job;  // given by the job: nothing claimed
  EXPECT_FALSE(check_plan(robot).has_value());
}

TEST(PlanOrigin, AdvisedPlansClaimNoDefaultsAndPass) {
  const Advice a = advise(figure("arch").shape, soma_tables(), complete(), nullptr);
  ASSERT_EQ(a.status, AdviceStatus::advised) << a.reason;
  PlanResult r;
  ASSERT_TRUE(plannable(figure("arch").shape, soma(), a.layout, RobotSettings{}, &r));
  EXPECT_EQ(r.plans[0].origin.presentations, Origin::job);
  Plan claimed = r.plans[0];
  claimed.origin.presentations = Origin::defaults;  // a false claim
  auto v = check_plan(claimed);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->rule, "9 default presentations");
  EXPECT_EQ(v->part, "zed");
}

TEST(PlanOrigin, OtherPartSetsDefaultsFollowTheRuleTheCheckerReads) {
  // The checker's own reading of RULES.md 2 for other sets agrees with default_layout.
  const PartSet parts = small_parts({"##\n#.", "###", "###\n.#."});
  PlanResult r;
  bool planned = false;
  for (const char* shape :
       {"#####\n#####\n", "##\n##\n\n##\n##\n\n##\n..\n", "####\n\n####\n\n##..\n",
        "###\n###\n\n###\n#..\n", "###\n##.\n\n###\n##.\n"})
    if (!planned)
      planned =
          plannable(parse_shape_text(shape), parts, default_layout(parts), RobotSettings{}, &r);
  ASSERT_TRUE(planned);
  EXPECT_EQ(r.plans[0].origin.presentations, Origin::defaults);
  Plan flat = r.plans[0];
  for (Step& s : flat.steps)  // the tee lying flat has no isolated cubie up; standing it has
    if (s.part == "p2") s.presented = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}};
  auto v = check_plan(flat);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->rule, "9 default presentations") << to_string(*v);
}

}  // namespace
}  // namespace somaplan
