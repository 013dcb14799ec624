#include "somaplan/assemble/plan_transform.h"

#include <algorithm>

#include "somaplan/assemble/assembly.h"

namespace somaplan {
namespace {

int floor_half(int v) {
  return v >= 0 ? v / 2 : -((-v + 1) / 2);
}

// A finger axis (unsigned) after the turn: odd quarter turns swap x and y.
FingerAxis move_axis(FingerAxis a, const TableMove& m) {
  if (m.quarter_turns % 2 == 0) return a;
  return a == FingerAxis::x ? FingerAxis::y : FingerAxis::x;
}

Grasp move_grasp(const Grasp& g, const TableMove& m) {
  return {move_cell(g.cubie, m), move_axis(g.axis, m)};
}

// A push is a signed direction along an axis: turn the vector, read back axis and sign.
Push move_push(const Push& p, const TableMove& m) {
  const Cell dir = p.axis == FingerAxis::x ? Cell{p.direction, 0, 0} : Cell{0, p.direction, 0};
  const Cell turned = axis_turn(2, m.quarter_turns).apply(dir);
  Push out;
  out.axis = turned.x != 0 ? FingerAxis::x : FingerAxis::y;
  out.direction = turned.x != 0 ? turned.x : turned.y;
  out.displaced = move_cells(p.displaced, m);
  return out;
}

}  // namespace

Cell move_cell(Cell c, const TableMove& m) {
  return axis_turn(2, ((m.quarter_turns % 4) + 4) % 4).apply(c) + m.offset;
}

Cells move_cells(const Cells& cells, const TableMove& m) {
  Cells out;
  out.reserve(cells.size());
  for (Cell c : cells) out.push_back(move_cell(c, m));
  return sorted(std::move(out));
}

Cells canonical_table_form(const Cells& cells) {
  Cells best;
  for (int q = 0; q < 4; ++q) {
    Cells c = normalize(rotate(cells, axis_turn(2, q)));
    if (q == 0 || c < best) best = std::move(c);
  }
  return best;
}

std::optional<TableMove> find_table_move(const Cells& from, const Cells& to) {
  if (from.empty() || from.size() != to.size()) return std::nullopt;
  const Cells target = sorted(to);
  const Cell to_min = bounding_box(target).min;
  for (int q = 0; q < 4; ++q) {
    const Cells turned = rotate(from, axis_turn(2, q));
    const TableMove m{q, to_min - bounding_box(turned).min};
    if (translate(turned, m.offset) == target) return m;
  }
  return std::nullopt;
}

Cell centre_cell(const Cells& cells) {
  const Box b = bounding_box(cells);
  return {floor_half(b.min.x + b.max.x), floor_half(b.min.y + b.max.y), 0};
}

std::optional<Plan> move_plan(const Plan& plan, const TableMove& m) {
  Plan out = plan;
  out.target.cells = move_cells(plan.target.cells, m);
  out.centre = centre_cell(out.target.cells);
  for (Step& s : out.steps) {
    s.final_cells = move_cells(s.final_cells, m);
    s.put_grasp = move_grasp(s.put_grasp, m);
    if (s.push) s.push = move_push(*s.push, m);
  }
  if (!assign_pads(out)) return std::nullopt;  // RULES.md 7 is directional
  return out;
}

}  // namespace somaplan
