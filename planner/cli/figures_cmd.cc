// somaplan figures [NAME] [--json]: the shipped library (library.h). Without NAME, every puzzle
// and figure with its volume, published count and source; with NAME, that figure (or puzzle)
// drawn as layered text (docs/input-formats.md).
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "somaplan/core/errors.h"
#include "somaplan/input/io.h"
#include "somaplan/input/library.h"

namespace {

using namespace somaplan;

struct FiguresOptions {
  std::string name;
  bool json = false;
};

nlohmann::json count_json(const PublishedCount& c) {
  return {{"value", c.value}, {"kind", to_string(c.kind)}, {"source", c.source}};
}

nlohmann::json figure_json(const Figure& f) {
  nlohmann::json counts = nlohmann::json::array();
  for (const PublishedCount& c : f.counts) counts.push_back(count_json(c));
  return {{"name", f.name},
          {"puzzle", f.puzzle},
          {"volume", f.shape.cells.size()},
          {"published_count",
           f.has_published_count ? nlohmann::json(f.published_count) : nlohmann::json(nullptr)},
          {"count_kind", f.has_published_count ? nlohmann::json(to_string(f.count_kind))
                                               : nlohmann::json(nullptr)},
          {"counts", counts},
          {"source", f.source},
          {"cells", cells_to_json(f.shape.cells)}};
}

nlohmann::json puzzle_json(const Puzzle& p) {
  return {{"name", p.name},
          {"description", p.description},
          {"source", p.source},
          {"volume", volume(p.parts)},
          {"parts", parts_to_json(p.parts)}};
}

std::string count_text(const Figure& f) {
  if (!f.has_published_count) return "?";
  std::string s;
  for (const PublishedCount& c : f.counts) {
    if (!s.empty()) s += ", ";
    s += std::to_string(c.value) + " " + to_string(c.kind);
  }
  return s;
}

int list(bool as_json) {
  if (as_json) {
    nlohmann::json j = {{"puzzles", nlohmann::json::array()}, {"figures", nlohmann::json::array()}};
    for (const Puzzle& p : puzzles()) j["puzzles"].push_back(puzzle_json(p));
    for (const Figure& f : figures()) j["figures"].push_back(figure_json(f));
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("puzzles:\n");
  for (const Puzzle& p : puzzles())
    std::printf("  %-20s %2zu parts %3d cubies  %s\n", p.name.c_str(), p.parts.size(),
                volume(p.parts), p.description.c_str());
  std::printf(
      "\nfigures (published solutions: fixed = fixed-position, rotation = up to rotation,\n"
      "rotation_reflection = up to rotation and reflection with mirror parts swapped):\n");
  for (const Figure& f : figures())
    std::printf("  %-20s %-20s %3zu cubies  %s\n      source: %s\n", f.name.c_str(),
                f.puzzle.c_str(), f.shape.cells.size(), count_text(f).c_str(), f.source.c_str());
  return 0;
}

int show(const std::string& name, bool as_json) {
  if (const Figure* f = find_figure(name)) {
    if (as_json) {
      std::printf("%s\n", figure_json(*f).dump(2).c_str());
    } else {
      std::printf("// %s (puzzle %s, %zu cubies; solutions: %s)\n// source: %s\n%s",
                  f->name.c_str(), f->puzzle.c_str(), f->shape.cells.size(), count_text(*f).c_str(),
                  f->source.c_str(), format_shape_text(f->shape.cells).c_str());
    }
    return 0;
  }
  if (const Puzzle* p = find_puzzle(name)) {
    if (as_json) {
      std::printf("%s\n", puzzle_json(*p).dump(2).c_str());
    } else {
      std::printf("// %s: %s\n// source: %s\n", p->name.c_str(), p->description.c_str(),
                  p->source.c_str());
      for (const Part& part : p->parts)
        std::printf("\n// part %s\n%s", part.name.c_str(), format_shape_text(part.cells).c_str());
    }
    return 0;
  }
  throw InputError(
      "unknown_figure", "",
      "no shipped figure or puzzle is named '" + name + "' ('somaplan figures' lists them)");
}

}  // namespace

somaplan::cli::Run somaplan::cli::figures_command(CLI::App& cmd) {
  auto o = std::make_shared<FiguresOptions>();
  cmd.footer(
      "Lists the shipped puzzles (part sets) and figures (targets) with their volumes, published\n"
      "numbers of solutions and sources. With NAME, draws that figure as layered text (bottom\n"
      "layer first, far row first) or lists that puzzle's parts. Names are case-insensitive.");
  cmd.add_option("NAME", o->name, "a figure or puzzle");
  cmd.add_flag("--json", o->json, "the same as JSON (cells included)");
  return [o] { return o->name.empty() ? list(o->json) : show(o->name, o->json); };
}
