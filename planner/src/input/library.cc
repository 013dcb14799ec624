// The shipped puzzles and figures (library.h). Built once, on first use, from compiled-in data.
#include "somaplan/input/library.h"

#include <algorithm>
#include <cctype>

#include "library_data.h"
#include "somaplan/input/io.h"

namespace somaplan {
namespace {

bool same_name(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

Part part(std::string name, const Cells& cells) {
  return {std::move(name), normalize(cells)};
}

std::vector<Puzzle> make_puzzles() {
  std::vector<Puzzle> out;
  out.push_back({"soma",
                 "Piet Hein's Soma cube: seven parts (one tricube, six tetracubes), 27 cubies",
                 "RULES.md section 1", soma_parts()});

  // Twelve pentacubes and one tetracube; none has its mirror image in the set, so only
  // rotations are symmetries of its problems.
  out.push_back({"bedlam",
                 "The Bedlam cube: thirteen parts (twelve pentacubes, one tetracube), 64 cubies",
                 "Bedlam cube (Bruce Bedlam); cells as given in somaplan issue 2",
                 {
                     part("F", {{1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {2, 2, 0}}),
                     part("X", {{1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {1, 2, 0}}),
                     part("W", {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {2, 1, 0}, {2, 2, 0}}),
                     part("M", {{1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {1, 1, 1}}),
                     part("B", {{1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {1, 0, 1}}),
                     part("H", {{1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {0, 1, 1}}),
                     part("L", {{2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {0, 1, 1}}),
                     part("S", {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {0, 0, 1}}),
                     part("C", {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {0, 1, 1}}),
                     part("E", {{1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 1, 1}}),
                     part("I", {{1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 1, 1}}),
                     part("T", {{1, 0, 0}, {2, 0, 0}, {1, 1, 0}, {0, 1, 1}, {1, 1, 1}}),
                     part("Z", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 1}}),
                 }});

  // Six flat polyominoes of 2..7 cubies; being flat, each is its own mirror image.
  out.push_back(
      {"diabolical",
       "The Diabolical cube: six flat parts of 2, 3, 4, 5, 6 and 7 cubies, 27 cubies",
       "Professor Hoffmann, Puzzles Old and New (1893); part shapes as in ssoma "
       "(github.com/holmesrichards/ssoma, puzzles.txt)",
       {
           part("p2", {{0, 0, 0}, {1, 0, 0}}),
           part("p3", {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}),
           part("p4", {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {1, 0, 1}}),
           part("p5", {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, 0, 2}, {1, 0, 2}}),
           part("p6", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 1}, {1, 0, 1}, {0, 0, 2}}),
           part("p7",
                {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {1, 0, 1}, {0, 0, 2}, {1, 0, 2}, {2, 0, 2}}),
       }});

  // Repeated parts: six 1x2x2 blocks and three single cubies.
  PartSet sg;
  for (const char* name : {"b1", "b2", "b3", "b4", "b5", "b6"})
    sg.push_back(part(name, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}));
  for (const char* name : {"u1", "u2", "u3"}) sg.push_back(part(name, {{0, 0, 0}}));
  out.push_back({"slothouber_graatsma",
                 "The Slothouber-Graatsma puzzle: six 1x2x2 blocks and three cubies, 27 cubies",
                 "Jan Slothouber and William Graatsma; Wikipedia 'Slothouber-Graatsma puzzle'",
                 std::move(sg)});
  return out;
}

Figure figure(std::string name, std::string puzzle, std::string source, std::string_view text,
              std::vector<PublishedCount> counts) {
  Figure f;
  f.name = name;
  f.puzzle = std::move(puzzle);
  f.source = std::move(source);
  f.shape = parse_shape_text(text, std::move(name));
  f.shape.cells = normalize(f.shape.cells);
  if (!counts.empty()) {
    f.published_count = counts[0].value;
    f.count_kind = counts[0].kind;
    f.has_published_count = true;
  }
  f.counts = std::move(counts);
  return f;
}

std::vector<Figure> make_figures() {
  std::vector<Figure> out;
  for (const detail::FigureData& d : detail::soma_figure_data()) {
    std::vector<PublishedCount> counts;
    for (const detail::CountData& c : d.counts) counts.push_back({c.value, c.kind, c.source});
    out.push_back(figure(d.name, "soma", d.source, d.text, std::move(counts)));
  }
  const char* cube3 = "###\n###\n###\n\n###\n###\n###\n\n###\n###\n###\n";
  out.push_back(figure("bedlam", "bedlam", "the 4x4x4 cube",
                       "####\n####\n####\n####\n\n####\n####\n####\n####\n\n"
                       "####\n####\n####\n####\n\n####\n####\n####\n####\n",
                       {{19186, CountKind::rotation,
                         "somaplan issue 2; Wikipedia 'Bedlam cube' (19,186 solutions)"}}));
  out.push_back(figure("diabolical", "diabolical", "the 3x3x3 cube", cube3,
                       {{13, CountKind::rotation_reflection,
                         "Wikipedia 'Diabolical cube' (13 solutions, mirrored pairs not counted "
                         "as distinct)"}}));
  out.push_back(figure("slothouber_graatsma", "slothouber_graatsma", "the 3x3x3 cube", cube3,
                       {{1, CountKind::rotation_reflection,
                         "Wikipedia 'Slothouber-Graatsma puzzle' (unique up to rotations and "
                         "mirror reflections)"}}));
  return out;
}

}  // namespace

const char* to_string(CountKind kind) {
  switch (kind) {
    case CountKind::fixed:
      return "fixed";
    case CountKind::rotation:
      return "rotation";
    case CountKind::rotation_reflection:
      return "rotation_reflection";
  }
  return "?";
}

const std::vector<Puzzle>& puzzles() {
  static const std::vector<Puzzle> table = make_puzzles();
  return table;
}

const std::vector<Figure>& figures() {
  static const std::vector<Figure> table = make_figures();
  return table;
}

const Puzzle* find_puzzle(std::string_view name) {
  for (const Puzzle& p : puzzles())
    if (same_name(p.name, name)) return &p;
  return nullptr;
}

const Figure* find_figure(std::string_view name) {
  for (const Figure& f : figures())
    if (same_name(f.name, name)) return &f;
  return nullptr;
}

}  // namespace somaplan
