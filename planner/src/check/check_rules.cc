// One function per rule of RULES.md that a plan can break (see check_rules.h). Each states the
// rule's text in its comment and reports, when broken, the cells and parts involved.
#include <algorithm>

#include "check_rules.h"
#include "somaplan/plan/plan_json.h"

namespace somaplan::check {
namespace {

std::string cell_text(Cell c) {
  return to_string(c);
}

std::string grasp_text(const Grasp& g) {
  return "grasp at " + cell_text(g.cubie) + " axis " + to_string(g.axis);
}

std::string tilt_text(int degrees) {
  std::string s;
  if (degrees > 0) s.push_back('+');
  s += std::to_string(degrees);
  return s;
}

int floor_half(int s) {
  return s >= 0 ? s / 2 : -((-s + 1) / 2);
}

int dot(Cell a, Cell b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

bool valid_tilt(int t) {
  return t == -90 || t == 0 || t == 90;
}

bool face_connected_cells(const Cells& cells) {
  if (cells.empty()) return false;
  std::vector<char> seen(cells.size(), 0);
  std::vector<size_t> todo{0};
  seen[0] = 1;
  size_t reached = 1;
  while (!todo.empty()) {
    const Cell c = cells[todo.back()];
    todo.pop_back();
    for (size_t j = 0; j < cells.size(); ++j) {
      if (seen[j]) continue;
      const Cell d = cells[j] - c;
      if (std::abs(d.x) + std::abs(d.y) + std::abs(d.z) != 1) continue;
      seen[j] = 1;
      ++reached;
      todo.push_back(j);
    }
  }
  return reached == cells.size();
}

// RULES.md 3, for a downward grasp with `a` present: g is a cubie of the part, in its top
// layer, and both finger cells hold nothing (neither the part nor the assemblage).
std::optional<Violation> downward_grasp(const Cells& cells, const Grasp& grasp, const Assemblage* a,
                                        const char* rule, const std::string& what) {
  if (!contains(cells, grasp.cubie))
    return broken(rule, what + " cubie " + cell_text(grasp.cubie) + " is not a cubie of the part",
                  {grasp.cubie});
  const int top = max_z(cells);
  if (grasp.cubie.z != top)
    return broken(rule,
                  what + " cubie " + cell_text(grasp.cubie) +
                      " is not in the part's top layer (z = " + std::to_string(top) + ")",
                  {grasp.cubie});
  for (int side : {1, -1}) {
    const Cell u = unit(grasp.axis);
    const Cell f = grasp.cubie + Cell{side * u.x, side * u.y, 0};
    if (contains(cells, f))
      return broken(rule,
                    "finger cell " + cell_text(f) + " of " + what + " " + grasp_text(grasp) +
                        " holds a cubie of the part itself",
                    {f, grasp.cubie});
    if (a && a->occupied(f))
      return broken(rule,
                    "finger cell " + cell_text(f) + " of " + what + " " + grasp_text(grasp) +
                        " is occupied by " + a->name(a->owner(f)),
                    {f, grasp.cubie});
  }
  return std::nullopt;
}

// RULES.md 4.1 with the rule id given (the final pose, or the displaced pose of a push).
std::optional<Violation> path_free(const Cells& cells, const Assemblage& a, const char* rule,
                                   const std::string& what) {
  if (a.empty()) return std::nullopt;
  for (Cell c : cells)
    for (int z = c.z + 1; z <= a.top_z(); ++z) {
      const Cell above{c.x, c.y, z};
      if (a.occupied(above))
        return broken(rule,
                      "cubicle " + cell_text(above) + " of " + a.name(a.owner(above)) +
                          " lies above cubie " + cell_text(c) + " of the " + what,
                      {above, c});
    }
  return std::nullopt;
}

std::optional<Violation> clearance(const Grasp& grasp, const Assemblage& a, const char* rule) {
  if (a.empty() || grasp.cubie.z >= a.max_z()) return std::nullopt;
  return broken(rule,
                "gripped cubie " + cell_text(grasp.cubie) +
                    " is below the top of the assemblage (z = " + std::to_string(a.max_z()) + ")",
                {grasp.cubie});
}

}  // namespace

std::optional<Violation> broken(std::string rule, std::string message, Cells cells) {
  Violation v;
  v.rule = std::move(rule);
  v.message = std::move(message);
  v.cells = std::move(cells);
  return v;
}

// RULES.md 1: "The target ... its lowest layer stands on the table (z = 0)."
std::optional<Violation> rule1_target(const Shape& target) {
  if (target.cells.empty()) return broken("1 target", "the target has no cells");
  for (size_t i = 0; i < target.cells.size(); ++i)
    for (size_t j = i + 1; j < target.cells.size(); ++j)
      if (target.cells[i] == target.cells[j])
        return broken("1 target", "target cell " + cell_text(target.cells[i]) + " is listed twice",
                      {target.cells[i]});
  if (const int z = min_z(target.cells); z != 0)
    return broken("1 target", "the target's lowest layer is z = " + std::to_string(z) +
                                  ", not the table (z = 0)");
  return std::nullopt;
}

// RULES.md 1: "A part is a set of face-connected cells ... A part set is a list of named parts";
// "Its volume must equal the part set's volume."
std::optional<Violation> rule1_part_set(const PartSet& parts, const Shape& target) {
  if (parts.empty()) return broken("1 parts", "the part set is empty");
  size_t volume = 0;
  for (size_t i = 0; i < parts.size(); ++i) {
    const Part& p = parts[i];
    if (p.name.empty()) return broken("1 parts", "part " + std::to_string(i) + " has no name");
    for (size_t j = 0; j < i; ++j)
      if (parts[j].name == p.name) return broken("1 parts", "two parts are named " + p.name);
    if (p.cells.empty()) return broken("1 parts", "part " + p.name + " has no cells");
    if (has_duplicates(p.cells))
      return broken("1 parts", "part " + p.name + " lists a cell twice", p.cells);
    if (!face_connected_cells(p.cells))
      return broken("1 parts", "part " + p.name + " is not face-connected", p.cells);
    volume += p.cells.size();
  }
  if (volume != target.cells.size())
    return broken("1 parts", "the parts' volume " + std::to_string(volume) +
                                 " differs from the target's " +
                                 std::to_string(target.cells.size()));
  return std::nullopt;
}

// RULES.md 2: "the centre cell (floor((xmin+xmax)/2), floor((ymin+ymax)/2), 0) of the target's
// bounding box".
std::optional<Violation> rule2_centre(const Shape& target, Cell centre) {
  Cell lo = target.cells[0], hi = target.cells[0];
  for (Cell c : target.cells) {
    lo = {std::min(lo.x, c.x), std::min(lo.y, c.y), 0};
    hi = {std::max(hi.x, c.x), std::max(hi.y, c.y), 0};
  }
  const Cell want{floor_half(lo.x + hi.x), floor_half(lo.y + hi.y), 0};
  if (centre == want) return std::nullopt;
  return broken("2 centre",
                "centre is " + cell_text(centre) +
                    " but the centre cell of the target's bounding box is " + cell_text(want),
                {centre, want});
}

// RULES.md 2: "Each part is presented ... resting on the table, stable (section 6)."
std::optional<Violation> rule2_presented(const Part& part, const Cells& presented, Cells& sa,
                                         Cells& sb) {
  if (!congruent_to_part(part.cells, presented, sa, sb))
    return broken("2 presented", "the presented cells are not a pose of " + part.name, presented);
  if (const int z = min_z(presented); z != 0)
    return broken(
        "2 presented",
        "the presented pose does not rest on the table (lowest z is " + std::to_string(z) + ")",
        presented);
  return std::nullopt;
}

// RULES.md 6: "stable when the centre of its cubie centres, seen from above, lies strictly
// inside the convex hull of the squares of its lowest layer."
std::optional<Violation> rule6_stable(const Cells& cells, const char* what) {
  if (stable_resting(cells)) return std::nullopt;
  return broken("6 stable",
                std::string(what) +
                    " is not stable: the centre of its cubies, seen from above, is not strictly "
                    "inside the hull of its lowest layer",
                cells);
}

// RULES.md 3: "The acquisition is always downward. get ... needs both finger axes free at g (an
// isolated up cubie) ... pick = one grasp." At the presentation location nothing else is
// present, so only the part's own cubies can block a finger. Reading: pick is allowed wherever
// one grasp is valid, even where a get would be.
std::optional<Violation> rule3_acquisition(const Cells& presented, Acquisition acquisition,
                                           const Grasp& grasp) {
  if (!contains(presented, grasp.cubie))
    return broken("3 cubie",
                  "acquisition grasp cubie " + cell_text(grasp.cubie) +
                      " is not a cubie of the presented part",
                  {grasp.cubie});
  if (const int top = max_z(presented); grasp.cubie.z != top)
    return broken("3.2 top layer",
                  "acquisition grasp cubie " + cell_text(grasp.cubie) +
                      " is not in the presented part's top layer (z = " + std::to_string(top) + ")",
                  {grasp.cubie});
  for (FingerAxis axis :
       {grasp.axis, grasp.axis == FingerAxis::x ? FingerAxis::y : FingerAxis::x}) {
    const bool own = axis == grasp.axis;
    if (!own && acquisition != Acquisition::get) break;
    for (int side : {1, -1}) {
      const Cell u = unit(axis);
      const Cell f = grasp.cubie + Cell{side * u.x, side * u.y, 0};
      if (!contains(presented, f)) continue;
      if (own)
        return broken("3.1 fingers",
                      "finger cell " + cell_text(f) + " of acquisition " + grasp_text(grasp) +
                          " holds a cubie of the part",
                      {f, grasp.cubie});
      return broken("3 get",
                    "get needs both finger axes free at " + cell_text(grasp.cubie) +
                        ", but finger cell " + cell_text(f) + " of axis " + to_string(axis) +
                        " holds a cubie of the part (a pick would do)",
                    {f, grasp.cubie});
    }
  }
  return std::nullopt;
}

void hold(const Cells& cells, const Grasp& grasp, Held& held) {
  held.cells.clear();
  for (Cell c : cells) held.cells.push_back(c - grasp.cubie);
  held.axis = grasp.axis;
}

bool reaches(const Held& held, const Rotation& after, const Grasp& to, const Cells& pose_sorted,
             Cells& scratch) {
  if (held.cells.size() != pose_sorted.size()) return false;
  const Cell want_axis = unit(to.axis);
  for (int k = 0; k < 4; ++k) {
    const Rotation turn = quarter_turn(2, k);
    const Cell a = turn.apply(unit(held.axis));
    if (std::abs(a.x) != want_axis.x || std::abs(a.y) != want_axis.y) continue;
    const Rotation m = product(after, turn);
    scratch.clear();
    for (Cell c : held.cells) scratch.push_back(m.apply(c) + to.cubie);
    std::sort(scratch.begin(), scratch.end());
    if (scratch == pose_sorted) return true;
  }
  return false;
}

// RULES.md 5: "one manipulation at a time (default at most 2 per part)".
std::optional<Violation> rule5_count(const Step& step, const RobotSettings& robot) {
  if (static_cast<int>(step.manipulations.size()) <= robot.max_manipulations) return std::nullopt;
  return broken("5 count", std::to_string(step.manipulations.size()) +
                               " manipulations, the robot allows at most " +
                               std::to_string(robot.max_manipulations));
}

// RULES.md 5.1 put-down: "the gripper may first tilt by -90, 0 or +90 degrees about the finger
// axis, turning the part about the gripped cubie; the part is set down resting on the table and
// released. The pose on the table must be stable (section 6), and the gripped cubie must not be
// in the part's bottom layer there."
// RULES.md 5.2 get: "untilted (downward) or tilted by +-90 about its finger axis ... the grasp
// must be valid on the table (section 3, nearest the gripper along that approach) and its cubie
// not in the part's bottom layer; a tilted get is followed by untilting".
std::optional<Violation> rule5_manipulation(const Manipulation& m, int index,
                                            const RobotSettings& robot, Held& held,
                                            Cells& scratch_a, Cells& scratch_b) {
  const std::string what = "manipulation " + std::to_string(index);
  for (auto [tilt, name] : {std::pair{m.put_tilt, "put"}, std::pair{m.get_tilt, "get"}}) {
    if (!valid_tilt(tilt))
      return broken("5 tilt",
                    what + ": " + name + " tilt " + std::to_string(tilt) + " is not -90, 0 or +90");
    if (tilt != 0 && !robot.allow_tilt)
      return broken("5 tilt", what + ": " + name + " tilt " + tilt_text(tilt) +
                                  " but the wrist does not tilt (allow_tilt is false)");
  }

  // 5.1: the table pose.
  const Cells& table = m.table;
  if (table.empty()) return broken("5.1 table", what + ": the table pose has no cells");
  if (has_duplicates(table))
    return broken("5.1 table", what + ": the table pose lists a cell twice", table);
  if (const int z = min_z(table); z != 0)
    return broken("5.1 table",
                  what + ": the table pose does not rest on the table (lowest z is " +
                      std::to_string(z) + ")",
                  table);
  if (!contains(table, m.put_grasp.cubie))
    return broken("5.1 table",
                  what + ": put grasp cubie " + cell_text(m.put_grasp.cubie) +
                      " is not a cubie of the table pose",
                  {m.put_grasp.cubie});
  scratch_b.assign(table.begin(), table.end());
  std::sort(scratch_b.begin(), scratch_b.end());
  const Rotation put_tilt = quarter_turn(static_cast<int>(m.put_grasp.axis), m.put_tilt / 90);
  if (!reaches(held, put_tilt, m.put_grasp, scratch_b, scratch_a))
    return broken("5.1 table",
                  what + ": the table pose with put " + grasp_text(m.put_grasp) +
                      " is not the held part turned about the vertical, tilted " +
                      tilt_text(m.put_tilt) + " about +" + to_string(m.put_grasp.axis) +
                      " through the gripped cubie, and set down",
                  table);
  if (auto v = rule6_stable(table, "the table pose")) {
    v->message = what + ": " + v->message;
    return v;
  }
  if (m.put_grasp.cubie.z == 0)
    return broken("5.1 bottom",
                  what + ": the gripped cubie " + cell_text(m.put_grasp.cubie) +
                      " is in the table pose's bottom layer",
                  {m.put_grasp.cubie});

  // 5.2: the get.
  const Grasp& get = m.get_grasp;
  if (!contains(table, get.cubie))
    return broken(
        "5.2 cubie",
        what + ": get grasp cubie " + cell_text(get.cubie) + " is not a cubie of the table pose",
        {get.cubie});
  const Cell pointing =
      quarter_turn(static_cast<int>(get.axis), m.get_tilt / 90).apply(Cell{0, 0, -1});
  int nearest = dot(table[0], pointing);
  for (Cell c : table) nearest = std::min(nearest, dot(c, pointing));
  if (dot(get.cubie, pointing) != nearest)
    return broken("5.2 nearest",
                  what + ": get grasp cubie " + cell_text(get.cubie) +
                      " is not nearest the gripper approaching along " + cell_text(pointing) +
                      " (get tilt " + tilt_text(m.get_tilt) + " about +" + to_string(get.axis) +
                      ")",
                  {get.cubie});
  if (get.cubie.z == 0)
    return broken(
        "5.2 bottom",
        what + ": get grasp cubie " + cell_text(get.cubie) + " is in the table pose's bottom layer",
        {get.cubie});
  for (int side : {1, -1}) {
    const Cell u = unit(get.axis);
    const Cell f = get.cubie + Cell{side * u.x, side * u.y, 0};
    if (contains(table, f))
      return broken("5.2 fingers",
                    what + ": finger cell " + cell_text(f) + " of get " + grasp_text(get) +
                        " holds a cubie of the part",
                    {f, get.cubie});
    if (f.z < 0)
      return broken("5.2 fingers",
                    what + ": finger cell " + cell_text(f) + " of get " + grasp_text(get) +
                        " is below the table top",
                    {f, get.cubie});
  }

  // Untilt: the gripper turns back to pointing down, turning the part with it.
  const Rotation untilt = quarter_turn(static_cast<int>(get.axis), -m.get_tilt / 90);
  scratch_a.clear();
  for (Cell c : table) scratch_a.push_back(untilt.apply(c - get.cubie));
  held.cells.swap(scratch_a);
  held.axis = get.axis;
  return std::nullopt;
}

// RULES.md 5: "Between acquisition and put, the robot may turn the held part about the vertical
// axis by any multiple of 90 degrees for free."
std::optional<Violation> rule5_put_reachable(const Held& held, const Cells& final_cells,
                                             const Grasp& put_grasp, Cells& scratch_a,
                                             Cells& scratch_b) {
  scratch_b.assign(final_cells.begin(), final_cells.end());
  std::sort(scratch_b.begin(), scratch_b.end());
  if (contains(final_cells, put_grasp.cubie) &&
      reaches(held, quarter_turn(2, 0), put_grasp, scratch_b, scratch_a))
    return std::nullopt;
  return broken("5 chain",
                "the final cells with put " + grasp_text(put_grasp) +
                    " are not the part as held (finger axis " + to_string(held.axis) +
                    ") turned about the vertical",
                final_cells);
}

// RULES.md 1: "A part placement is one of the 24 proper rotations of the part followed by a
// translation."
std::optional<Violation> rule1_final_congruent(const Part& part, const Cells& final_cells,
                                               Cells& sa, Cells& sb) {
  if (congruent_to_part(part.cells, final_cells, sa, sb)) return std::nullopt;
  return broken("1 congruent", "the final cells are not a placement of " + part.name, final_cells);
}

// RULES.md 1: "The target ... is a set of cells whose union of parts must equal it exactly."
std::optional<Violation> rule1_cover(const Cells& final_cells, const Assemblage& a) {
  for (Cell c : final_cells) {
    const int owner = a.owner(c);
    if (owner == Assemblage::kOutside)
      return broken("1 cover", "final cell " + cell_text(c) + " is not a cubicle of the target",
                    {c});
    if (owner >= 0)
      return broken("1 cover",
                    "final cell " + cell_text(c) + " is already filled by " + a.name(owner), {c});
  }
  return std::nullopt;
}

// RULES.md 4.1: "no cell of A lies above any cubie of P (same x, y, larger z)."
std::optional<Violation> rule4_1_path(const Cells& cells, const Assemblage& a) {
  return path_free(cells, a, "4.1 path", "part");
}

// RULES.md 4.2: "every cubie of P that has no cubie of P directly below it has directly below it
// either the table (z = 0) or a cell of A."
std::optional<Violation> rule4_2_support(const Cells& cells, const Assemblage& a) {
  for (Cell c : cells) {
    const Cell below{c.x, c.y, c.z - 1};
    if (c.z == 0 || contains(cells, below) || a.occupied(below)) continue;
    return broken("4.2 support",
                  "cubie " + cell_text(c) + " has neither the table nor the assemblage below it",
                  {c});
  }
  return std::nullopt;
}

// RULES.md 4.3: "the grasp is valid (section 3) with A present."
std::optional<Violation> rule4_3_fingers(const Cells& cells, const Grasp& grasp,
                                         const Assemblage& a) {
  return downward_grasp(cells, grasp, &a, "4.3 fingers", "put");
}

// RULES.md 4.4: "the gripped cubie is not below the level of any cubie of A (g.z >= max z of A)."
std::optional<Violation> rule4_4_clearance(const Grasp& grasp, const Assemblage& a) {
  return clearance(grasp, a, "4.4 clearance");
}

// RULES.md 4: "The last part only may instead be put down displaced by one cell along its finger
// axis (+a or -a), released, and pushed sideways into place along that axis. Then rules 1 and 2
// still hold for its final cells, and at the displaced pose: its cells are free of A, the path
// above them is free, the grasp is valid with A present, and gripper clearance holds. Support is
// not required at the displaced pose."
std::optional<Violation> rule4_push(const Step& step, bool last, const RobotSettings& robot,
                                    const Assemblage& a) {
  const Push& push = *step.push;
  if (!robot.allow_last_push)
    return broken("4 push", "the robot does not push parts (allow_last_push is false)");
  if (!last) return broken("4 push", "only the last part may be pushed");
  if (push.axis != step.put_grasp.axis)
    return broken("4 push", std::string("the push along ") + to_string(push.axis) +
                                " is not along the finger axis " + to_string(step.put_grasp.axis));
  if (push.direction != 1 && push.direction != -1)
    return broken("4 push",
                  "push direction " + std::to_string(push.direction) + " is not +1 or -1");
  const Cell u = unit(push.axis);
  const Cell shift{push.direction * u.x, push.direction * u.y, 0};
  bool shifted =
      push.displaced.size() == step.final_cells.size() && !has_duplicates(push.displaced);
  for (Cell c : push.displaced) shifted = shifted && contains(step.final_cells, c - shift);
  if (!shifted)
    return broken("4 push",
                  "the displaced cells are not the final cells shifted by " + cell_text(shift),
                  push.displaced);
  for (Cell c : push.displaced)
    if (a.occupied(c))
      return broken("4 push free",
                    "displaced cell " + cell_text(c) + " is occupied by " + a.name(a.owner(c)),
                    {c});
  if (auto v = path_free(push.displaced, a, "4 push path", "displaced part")) return v;
  const Grasp held{step.put_grasp.cubie + shift, step.put_grasp.axis};
  if (auto v = downward_grasp(push.displaced, held, &a, "4 push fingers", "displaced")) return v;
  return clearance(held, a, "4 push clearance");
}

// RULES.md 7: "Per axis, independently: a part with no other part touching its -x faces has
// x-offset 0; otherwise its x-offset is 1 + the largest x-offset of the parts touching its -x
// faces ... If the touching relation along an axis has a cycle ... not assemblable."
std::optional<Violation> rule7_pad_offsets(const std::vector<const Cells*>& finals,
                                           const std::vector<std::string>& names,
                                           std::vector<std::pair<int, int>>& offsets) {
  const int n = static_cast<int>(finals.size());
  std::vector<std::pair<Cell, int>> owner;
  for (int i = 0; i < n; ++i)
    for (Cell c : *finals[i]) owner.push_back({c, i});
  std::sort(owner.begin(), owner.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  auto owner_of = [&](Cell c) {
    auto it = std::lower_bound(owner.begin(), owner.end(), c,
                               [](const auto& e, Cell v) { return e.first < v; });
    return it != owner.end() && it->first == c ? it->second : -1;
  };
  offsets.assign(n, {0, 0});
  for (int axis = 0; axis < 2; ++axis) {
    const Cell step = axis == 0 ? Cell{1, 0, 0} : Cell{0, 1, 0};
    std::vector<std::vector<int>> touching(n);  // parts touching i's -axis faces
    for (int i = 0; i < n; ++i)
      for (Cell c : *finals[i]) {
        const int q = owner_of(c - step);
        if (q >= 0 && q != i &&
            std::find(touching[i].begin(), touching[i].end(), q) == touching[i].end())
          touching[i].push_back(q);
      }
    // Longest chains by Kahn's topological order over "q touches i's -axis faces" (q before i).
    std::vector<std::vector<int>> touched(n);  // parts whose -axis faces i touches
    std::vector<int> waiting(n), offset(n, 0), ready;
    for (int i = 0; i < n; ++i) {
      waiting[i] = static_cast<int>(touching[i].size());
      if (waiting[i] == 0) ready.push_back(i);
      for (int q : touching[i]) touched[q].push_back(i);
    }
    int done = 0;
    while (!ready.empty()) {
      const int q = ready.back();
      ready.pop_back();
      ++done;
      for (int i : touched[q]) {
        offset[i] = std::max(offset[i], offset[q] + 1);
        if (--waiting[i] == 0) ready.push_back(i);
      }
    }
    if (done < n) {
      // Some part still waits: walk back through waiting parts until one repeats; the walk from
      // its first visit is a cycle.
      int i = 0;
      while (waiting[i] == 0) ++i;
      std::vector<int> walk;
      std::vector<char> seen(n, 0);
      while (!seen[i]) {
        seen[i] = 1;
        walk.push_back(i);
        for (int q : touching[i])
          if (waiting[q] > 0) {
            i = q;
            break;
          }
      }
      std::string parts;
      for (auto it = std::find(walk.begin(), walk.end(), i); it != walk.end(); ++it)
        parts += names[*it] + " ";
      return broken("7 cycle", "parts " + parts + "are interlocked along " +
                                   (axis == 0 ? "x" : "y") + ": the solution cannot be spaced");
    }
    for (int i = 0; i < n; ++i) (axis == 0 ? offsets[i].first : offsets[i].second) = offset[i];
  }
  return std::nullopt;
}

}  // namespace somaplan::check
