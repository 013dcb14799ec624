// Moving a plan on the table: a turn about the vertical axis and a translation.
//
// Gravity, the table and the robot's free vertical turn (RULES.md 5) make every assembly
// problem the same problem after such a move, so a plan for a shape answers the shape moved:
// the target-frame fields (target, final cells, put grasps, pushes) move, presented and
// regrasp-table poses (their own frames) do not, the centre is recomputed (RULES.md 2), and the
// pads are recomputed (RULES.md 7 is directional: +x pads are not +y pads).
#pragma once

#include <optional>

#include "somaplan/geometry/geometry.h"
#include "somaplan/plan/plan.h"

namespace somaplan {

// cell -> axis_turn(2, quarter_turns).apply(cell) + offset.
struct TableMove {
  int quarter_turns = 0;  // 0..3, +90 degrees each about +z
  Cell offset;
};

Cell move_cell(Cell c, const TableMove& m);
Cells move_cells(const Cells& cells, const TableMove& m);  // sorted

// The shape's canonical form under table moves: the least (lexicographic over the sorted cell
// list) of the normalized cells of its 4 vertical turns. Equal for a shape anywhere on the table
// and turned about the vertical; the z offset is normalized away as well.
Cells canonical_table_form(const Cells& cells);

// A move taking `from` exactly onto `to`, if one exists (the one with the fewest quarter turns).
std::optional<TableMove> find_table_move(const Cells& from, const Cells& to);

// The plan moved. Returns nullopt when the moved plan cannot be padded (assign_pads finds a
// cycle; a move never creates one, so this means the input plan was not valid).
std::optional<Plan> move_plan(const Plan& plan, const TableMove& m);

// RULES.md 2: (floor((xmin+xmax)/2), floor((ymin+ymax)/2), 0) of the cells' bounding box.
Cell centre_cell(const Cells& cells);

}  // namespace somaplan
