#include "adept_sim/execute.h"

#include <cmath>
#include <exception>

#include "link/module.h"
#include "somaplan/check/check.h"
#include "somaplan/core/errors.h"
#include "somaplan/input/io.h"

#if __has_include("somaplan/val2/val2_parse.h")
#include "somaplan/val2/val2_parse.h"
#define SOMAPLAN_SIM_HAS_VAL2_PARSE 1
#endif

namespace somaplan::adept_sim {

Cells assembled_cells(const Plan& plan) {
  Cells all;
  for (const Step& s : plan.steps)
    all.insert(all.end(), s.final_cells.begin(), s.final_cells.end());
  return sorted(all);
}

std::vector<std::string> replay_report(const Plan& plan) {
  std::vector<std::string> out;
  std::optional<Violation> v = check_plan(plan);
  const int stop = v ? (v->step < 0 ? 0 : v->step) : static_cast<int>(plan.steps.size());
  for (int i = 0; i < stop && i < static_cast<int>(plan.steps.size()); ++i)
    out.push_back("step " + std::to_string(i) + ": " + plan.steps[i].part + " placed");
  if (v) {
    out.push_back("*" + to_string(*v) + "*");
    out.push_back("Program stopped at step " + std::to_string(v->step));
    return out;
  }
  const Cells cells = assembled_cells(plan);
  if (cells.empty()) {
    out.push_back("Assembled: nothing");
    out.push_back("Program completed");
    return out;
  }
  // format_shape_text: one block of rows per layer, bottom first, blocks split by blank lines.
  const std::string text = format_shape_text(cells);
  std::vector<std::vector<std::string>> layers(1);
  size_t start = 0;
  while (start < text.size()) {
    size_t nl = text.find('\n', start);
    if (nl == std::string::npos) nl = text.size();
    std::string row = text.substr(start, nl - start);
    start = nl + 1;
    if (row.empty()) {
      if (!layers.back().empty()) layers.emplace_back();
      continue;
    }
    layers.back().push_back(row);
  }
  if (layers.back().empty()) layers.pop_back();
  const Box box = bounding_box(cells);
  out.push_back("Assembled: " + std::to_string(cells.size()) + " cubies in " +
                std::to_string(layers.size()) + " layers");
  for (size_t z = 0; z < layers.size(); ++z) {
    out.push_back("z = " + std::to_string(box.min.z + static_cast<int>(z)));
    for (const std::string& row : layers[z]) out.push_back(row);
  }
  out.push_back("Program completed");
  return out;
}

#ifdef SOMAPLAN_SIM_HAS_VAL2_PARSE

bool can_execute() {
  return true;
}

namespace {

// The robot knows its work cell (parts, presentations, settings) but not the intended
// assembly. The program's final zvpaticube(centre, xlo, xhi, nx, ylo, yhi, ny, nz) states the
// assemblage's bounding box about the centre cell; a box of that extent, centred on (0,0,0),
// gives the parser its frame. The target the checker then holds the plan to is what the
// program builds: the union of the final cells.
Cells frame_box(const Val2Module& module, const std::string& program) {
  const Val2Program* main = module.find(program);
  if (!main) throw InputError("val2_plan", "", "no program named " + program);
  for (const Val2Statement& st : main->body) {
    if (st.keyword != "CALL") continue;
    Val2Call call = parse_call(st);
    if (call.program != "zvpaticube") continue;
    if (call.args.size() < 8)
      throw InputError("val2_plan", "line " + std::to_string(st.line),
                       "zvpaticube needs 8 arguments");
    auto num = [&](int i) { return call.args[i].number; };
    const int xlo = static_cast<int>(std::lround(num(1) + 0.5));
    const int xhi = static_cast<int>(std::lround(num(2) - 0.5));
    const int ylo = static_cast<int>(std::lround(num(4) + 0.5));
    const int yhi = static_cast<int>(std::lround(num(5) - 0.5));
    const int nz = static_cast<int>(std::lround(num(7)));
    if (xlo > xhi || ylo > yhi || nz < 1 || (xhi - xlo + 1) * (yhi - ylo + 1) * nz > 100000)
      throw InputError("val2_plan", "line " + std::to_string(st.line),
                       "zvpaticube states an empty or oversized assemblage");
    Cells box;
    for (int z = 0; z < nz; ++z)
      for (int y = ylo; y <= yhi; ++y)
        for (int x = xlo; x <= xhi; ++x) box.push_back({x, y, z});
    return box;
  }
  throw InputError("val2_plan", "", "program " + program + " never calls zvpaticube");
}

}  // namespace

std::vector<std::string> execute_stored(const ProgramStore& store, const std::string& name,
                                        const WorkCell& cell) {
  // The stored programs as one module, the executed one first.
  std::vector<link::Program> programs;
  auto main = store.get(name);
  if (!main) return {"*Undefined program or variable name*"};
  programs.push_back({main->name, main->params, main->body});
  for (const auto& [key, p] : store.snapshot())
    if (p.name != main->name) programs.push_back({p.name, p.params, p.body});
  try {
    const std::string text = link::module_text(programs);
    Val2Header header;
    header.parts = cell.parts;
    header.layout = cell.layout;
    header.robot = cell.robot;
    header.target.name = main->name;
    header.target.cells = frame_box(parse_val2(text), main->name);
    Plan plan = plan_from_val2(text, header, main->name).plan;
    plan.target.cells = assembled_cells(plan);
    return replay_report(plan);
  } catch (const std::exception& e) {
    return {std::string("*Program error: ") + e.what() + "*"};
  }
}

#else

bool can_execute() {
  return false;
}

std::vector<std::string> execute_stored(const ProgramStore&, const std::string&, const WorkCell&) {
  return {"*Execution unavailable: adept-sim was built without the VAL II parser*"};
}

#endif

}  // namespace somaplan::adept_sim
