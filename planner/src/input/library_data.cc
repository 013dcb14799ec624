// The shipped Soma figures: shapes as layered text (docs/input-formats.md) and the numbers of
// solutions their sources publish. Generated once from the transcriptions named in each
// source field; edit by hand from now on. Orientation: the layer with more cubies at the
// bottom (the sources draw some figures upside down); counts do not depend on orientation.
#include "library_data.h"

namespace somaplan::detail {

const std::vector<FigureData>& soma_figure_data() {
  static const std::vector<FigureData> data = {
      {"apartment_building",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/apartment_building.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "###\n"
       ".##\n"
       "\n"
       "###\n"
       "##.\n"
       "\n"
       "###\n"
       ".##\n"
       "\n"
       "###\n"
       "##.\n"
       "\n"
       "###\n"
       ".##\n"
       "\n"
       "..#\n"
       "...\n"
       "\n"
       "..#\n"
       "...\n",
       {{41, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {41, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"arch",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/arch.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "...#...\n"
       "..###..\n"
       ".#####.\n"
       "#######\n"
       "##...##\n"
       "##...##\n"
       "\n"
       ".......\n"
       "...#...\n"
       ".......\n"
       ".......\n"
       ".......\n"
       "#.....#\n",
       {{4, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {8, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"bathtub",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/bathtub.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all); also Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaBathtub",
       "#####\n"
       "#####\n"
       "#####\n"
       "\n"
       "#####\n"
       "#...#\n"
       "#####\n",
       {{79, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {316, CountKind::fixed, "yass tests/test.opt_crn"}, {158, CountKind::rotation, "Puzzler SomaBathtub docstring"}}},
      {"battleship",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/battleship.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "#########\n"
       "#########\n"
       "\n"
       "..#####..\n"
       ".........\n"
       "\n"
       "...###...\n"
       ".........\n"
       "\n"
       "....#....\n"
       ".........\n",
       {{1, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {2, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"bench",
       "Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaBench",
       "#########\n"
       "#########\n"
       "\n"
       ".........\n"
       "#########\n",
       {{0, CountKind::rotation, "Puzzler SomaBench docstring"}}},
      {"bench_2",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/bench_2.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "#####\n"
       "#...#\n"
       "\n"
       "#####\n"
       "#####\n"
       "\n"
       "#####\n"
       "#...#\n"
       "\n"
       ".###.\n"
       ".....\n",
       {{64, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {128, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"building",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/building.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       ".###.\n"
       ".###.\n"
       "#####\n"
       "\n"
       ".###.\n"
       ".###.\n"
       ".....\n"
       "\n"
       ".###.\n"
       ".###.\n"
       ".....\n"
       "\n"
       ".###.\n"
       ".....\n"
       ".....\n"
       "\n"
       "..#..\n"
       ".....\n"
       ".....\n",
       {{18, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {36, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"canal",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/canal.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "#####\n"
       "#####\n"
       "#####\n"
       "\n"
       "##.##\n"
       "##.##\n"
       "##.##\n",
       {{294, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {1176, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"castle_1",
       "Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaCastle1 (design from Dennis Nehen's Soma Cube pages)",
       "####.\n"
       "#####\n"
       "#####\n"
       "#####\n"
       "#####\n"
       "\n"
       "#....\n"
       ".....\n"
       ".....\n"
       ".....\n"
       "#...#\n",
       {{6, CountKind::rotation, "Puzzler SomaCastle1 docstring"}}},
      {"castle_2",
       "Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaCastle2 (design from Dennis Nehen's Soma Cube pages)",
       "##.##\n"
       "#####\n"
       "#####\n"
       "#####\n"
       "##.##\n"
       "\n"
       "#...#\n"
       ".....\n"
       ".....\n"
       ".....\n"
       "#...#\n",
       {{10, CountKind::rotation, "Puzzler SomaCastle2 docstring"}}},
      {"chair",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/chair.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "###\n"
       "###\n"
       "###\n"
       "\n"
       "###\n"
       "###\n"
       "###\n"
       "\n"
       "###\n"
       "...\n"
       "...\n"
       "\n"
       "###\n"
       "...\n"
       "...\n"
       "\n"
       "###\n"
       "...\n"
       "...\n",
       {{130, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {260, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"church",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/church.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "#####\n"
       ".###.\n"
       "\n"
       "#####\n"
       ".....\n"
       "\n"
       "#####\n"
       ".....\n"
       "\n"
       "#####\n"
       ".....\n"
       "\n"
       ".###.\n"
       ".....\n"
       "\n"
       "..#..\n"
       ".....\n",
       {{7, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {14, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"clip",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/clip.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all); also Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaClip",
       "####\n"
       "#..#\n"
       "#...\n"
       "##..\n"
       "\n"
       "####\n"
       "#..#\n"
       "#...\n"
       "##..\n"
       "\n"
       "####\n"
       "#..#\n"
       "#...\n"
       "##..\n",
       {{10, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {40, CountKind::fixed, "yass tests/test.opt_crn"}, {20, CountKind::rotation, "Puzzler SomaClip docstring"}}},
      {"cornerstone",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/cornerstone.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all); also Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaCornerstone",
       "#####\n"
       "##...\n"
       "#....\n"
       "#....\n"
       "#....\n"
       "\n"
       "####.\n"
       "##...\n"
       "#....\n"
       "#....\n"
       ".....\n"
       "\n"
       "###..\n"
       "#....\n"
       "#....\n"
       ".....\n"
       ".....\n"
       "\n"
       "##...\n"
       "#....\n"
       ".....\n"
       ".....\n"
       ".....\n"
       "\n"
       "#....\n"
       ".....\n"
       ".....\n"
       ".....\n"
       ".....\n",
       {{5, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {10, CountKind::fixed, "yass tests/test.opt_crn"}, {10, CountKind::rotation, "Puzzler SomaCornerstone docstring"}}},
      {"cross",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/cross.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "######\n"
       "######\n"
       "######\n"
       "\n"
       ".#...#\n"
       "####.#\n"
       ".#...#\n",
       {{17, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {34, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"crystal",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/crystal.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all); also Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaCrystal",
       "###\n"
       "###\n"
       "###\n"
       "\n"
       "###\n"
       "###\n"
       "##.\n"
       "\n"
       "###\n"
       "##.\n"
       "#..\n"
       "\n"
       "##.\n"
       "#..\n"
       "...\n"
       "\n"
       "#..\n"
       "...\n"
       "...\n",
       {{1400, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {2800, CountKind::fixed, "yass tests/test.opt_crn"}, {2800, CountKind::rotation, "Puzzler SomaCrystal docstring"}}},
      {"cube",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/cube.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "###\n"
       "###\n"
       "###\n"
       "\n"
       "###\n"
       "###\n"
       "###\n"
       "\n"
       "###\n"
       "###\n"
       "###\n",
       {{240, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {11520, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"curved_wall",
       "Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaCurvedWall",
       ".###.\n"
       "##.##\n"
       "#...#\n"
       "\n"
       ".###.\n"
       "##.##\n"
       "#...#\n"
       "\n"
       ".###.\n"
       "##.##\n"
       "#...#\n",
       {{66, CountKind::rotation, "Puzzler SomaCurvedWall docstring"}}},
      {"dog",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/dog.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       ".#.#.\n"
       ".....\n"
       ".#.#.\n"
       "\n"
       ".###.\n"
       ".###.\n"
       ".###.\n"
       "\n"
       ".###.\n"
       ".###.\n"
       ".###.\n"
       "\n"
       ".....\n"
       ".#.##\n"
       ".....\n"
       "\n"
       ".....\n"
       "##...\n"
       ".....\n",
       {{12, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {24, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"duck",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/duck.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "####.\n"
       "####.\n"
       "####.\n"
       "\n"
       "####.\n"
       "####.\n"
       "####.\n"
       "\n"
       ".....\n"
       "...#.\n"
       ".....\n"
       "\n"
       ".....\n"
       "...##\n"
       ".....\n",
       {{335, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {670, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"elephant",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/elephant.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "###..\n"
       "#####\n"
       "###..\n"
       "\n"
       "###..\n"
       "####.\n"
       "###..\n"
       "\n"
       "..##.\n"
       "..##.\n"
       "..##.\n",
       {{239, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {478, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"fat_t",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/fat_t.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "###\n"
       "###\n"
       "###\n"
       "\n"
       "###\n"
       "###\n"
       "###\n"
       "\n"
       ".#.\n"
       ".#.\n"
       ".#.\n"
       "\n"
       ".#.\n"
       ".#.\n"
       ".#.\n"
       "\n"
       ".#.\n"
       ".#.\n"
       ".#.\n",
       {{70, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {280, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"fish_wall",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/fish_wall.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "..#.\n"
       ".###\n"
       "###.\n"
       "##..\n"
       "\n"
       "..#.\n"
       ".###\n"
       "###.\n"
       "##..\n"
       "\n"
       "..#.\n"
       ".###\n"
       "###.\n"
       "##..\n",
       {{83, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {332, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"high_wall",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/high_wall.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all); also Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaHighWall",
       "...##\n"
       "..##.\n"
       ".##..\n"
       "##...\n"
       "#....\n"
       "\n"
       "...##\n"
       "..##.\n"
       ".##..\n"
       "##...\n"
       "#....\n"
       "\n"
       "...##\n"
       "..##.\n"
       ".##..\n"
       "##...\n"
       "#....\n",
       {{23, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {92, CountKind::fixed, "yass tests/test.opt_crn"}, {46, CountKind::rotation, "Puzzler SomaHighWall docstring"}}},
      {"inverse_cross",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/inverse_cross.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "######\n"
       "######\n"
       "######\n"
       "\n"
       "#.###.\n"
       "....#.\n"
       "#.###.\n",
       {{12, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {24, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"knot",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/knot.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "..#..\n"
       ".###.\n"
       "#####\n"
       ".###.\n"
       "..#..\n"
       "\n"
       ".....\n"
       ".###.\n"
       ".###.\n"
       ".###.\n"
       ".....\n"
       "\n"
       ".....\n"
       "..#..\n"
       ".###.\n"
       "..#..\n"
       ".....\n",
       {{39, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {312, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"long_wall",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/long_wall.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all); also Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaLongWall",
       "....##\n"
       "...###\n"
       "..###.\n"
       ".###..\n"
       "###...\n"
       "##....\n"
       "\n"
       "....##\n"
       "...##.\n"
       "..##..\n"
       ".##...\n"
       "##....\n"
       "#.....\n",
       {{52, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {104, CountKind::fixed, "yass tests/test.opt_crn"}, {104, CountKind::rotation, "Puzzler SomaLongWall docstring"}}},
      {"paddlewheeler",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/paddlewheeler.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "..#..\n"
       "#####\n"
       "#####\n"
       "#####\n"
       "..#..\n"
       "\n"
       ".....\n"
       ".##..\n"
       "#####\n"
       ".##..\n"
       ".....\n"
       "\n"
       ".....\n"
       ".....\n"
       "..#..\n"
       ".....\n"
       ".....\n",
       {{37, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {74, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"poodle",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/poodle.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "###.##\n"
       "#####.\n"
       "###.##\n"
       "\n"
       "....#.\n"
       "#####.\n"
       "....#.\n"
       "\n"
       "......\n"
       "...###\n"
       "......\n"
       "\n"
       "......\n"
       "...##.\n"
       "......\n",
       {{10, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {20, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"pyramid",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/pyramid2.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all); also Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaPyramid",
       ".###.\n"
       "#####\n"
       "#####\n"
       "#####\n"
       ".###.\n"
       "\n"
       ".....\n"
       "..#..\n"
       ".###.\n"
       "..#..\n"
       ".....\n"
       "\n"
       ".....\n"
       ".....\n"
       "..#..\n"
       ".....\n"
       ".....\n",
       {{7, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {56, CountKind::fixed, "yass tests/test.opt_crn"}, {14, CountKind::rotation, "Puzzler SomaPyramid docstring"}}},
      {"scorpion",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/scorpion.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       ".....##\n"
       "...###.\n"
       "#######\n"
       "...###.\n"
       ".....##\n"
       "\n"
       ".......\n"
       ".....#.\n"
       "#######\n"
       ".....#.\n"
       ".......\n"
       "\n"
       ".......\n"
       ".......\n"
       "#......\n"
       ".......\n"
       ".......\n",
       {{1, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {2, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"screw",
       "Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaScrew",
       "..#\n"
       "###\n"
       "###\n"
       "#..\n"
       "..#\n"
       "\n"
       ".##\n"
       ".##\n"
       "##.\n"
       "##.\n"
       ".##\n"
       "\n"
       "...\n"
       "..#\n"
       "#..\n"
       "###\n"
       "###\n",
       {{14, CountKind::rotation, "Puzzler SomaScrew docstring"}}},
      {"shower_box",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/shower_box.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "####\n"
       "#..#\n"
       "#..#\n"
       "####\n"
       "\n"
       "####\n"
       "#...\n"
       "#...\n"
       "#..#\n"
       "\n"
       "##..\n"
       "#...\n"
       "....\n"
       "....\n"
       "\n"
       "##..\n"
       "##..\n"
       "....\n"
       "....\n",
       {{1, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {2, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"skew_1",
       "Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaSkew1",
       "###..\n"
       ".###.\n"
       "..###\n"
       "\n"
       "###..\n"
       ".###.\n"
       "..###\n"
       "\n"
       "###..\n"
       ".###.\n"
       "..###\n",
       {{244, CountKind::rotation, "Puzzler SomaSkew1 docstring"}}},
      {"skew_2",
       "Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaSkew2",
       "###....\n"
       "..###..\n"
       "....###\n"
       "\n"
       "###....\n"
       "..###..\n"
       "....###\n"
       "\n"
       "###....\n"
       "..###..\n"
       "....###\n",
       {{14, CountKind::rotation, "Puzzler SomaSkew2 docstring"}}},
      {"skyscraper",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/skyscraper.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "###\n"
       "###\n"
       "###\n"
       "\n"
       "###\n"
       "###\n"
       "###\n"
       "\n"
       "##.\n"
       "##.\n"
       "...\n"
       "\n"
       "##.\n"
       "##.\n"
       "...\n"
       "\n"
       "#..\n"
       "...\n"
       "...\n",
       {{916, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {1832, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"snake",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/snake.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "......###.\n"
       "....###...\n"
       "..###.....\n"
       "###.......\n"
       "\n"
       "......###.\n"
       "....###...\n"
       "..###.....\n"
       "###.......\n"
       "\n"
       "........#.\n"
       "..........\n"
       "..........\n"
       "..........\n"
       "\n"
       "........##\n"
       "..........\n"
       "..........\n"
       "..........\n",
       {{4, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {4, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"sofa",
       "Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaSofa",
       "#####\n"
       "#####\n"
       "#####\n"
       "\n"
       ".....\n"
       "#...#\n"
       "#####\n"
       "\n"
       ".....\n"
       ".....\n"
       "#####\n",
       {{32, CountKind::rotation, "Puzzler SomaSofa docstring"}}},
      {"spinner_wall",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/spinner_wall.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "##...\n"
       "#####\n"
       "...##\n"
       "\n"
       "##...\n"
       "#####\n"
       "...##\n"
       "\n"
       "##...\n"
       "#####\n"
       "...##\n",
       {{300, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {1200, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"square_wall",
       "Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaSquareWall",
       "#####\n"
       "#...#\n"
       "#...#\n"
       "\n"
       "#####\n"
       "#...#\n"
       "#...#\n"
       "\n"
       "#####\n"
       "#...#\n"
       "#...#\n",
       {{0, CountKind::rotation, "Puzzler SomaSquareWall docstring"}}},
      {"steamer",
       "Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaSteamer",
       "###..\n"
       "####.\n"
       "#####\n"
       ".####\n"
       "..###\n"
       "\n"
       ".....\n"
       ".##..\n"
       ".###.\n"
       "..##.\n"
       ".....\n"
       "\n"
       ".....\n"
       ".....\n"
       "..#..\n"
       ".....\n"
       ".....\n",
       {{152, CountKind::rotation, "Puzzler SomaSteamer docstring"}}},
      {"steps",
       "Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaSteps",
       "#####\n"
       "#####\n"
       "#####\n"
       "\n"
       ".###.\n"
       ".###.\n"
       ".###.\n"
       "\n"
       "..#..\n"
       "..#..\n"
       "..#..\n",
       {{164, CountKind::rotation, "Puzzler SomaSteps docstring"}}},
      {"throne",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/throne.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "###\n"
       "###\n"
       "###\n"
       "\n"
       "###\n"
       "#.#\n"
       "#.#\n"
       "\n"
       "###\n"
       "#.#\n"
       "...\n"
       "\n"
       "###\n"
       "###\n"
       "...\n",
       {{179, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {358, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"tower",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/tower.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "#######\n"
       "#######\n"
       "\n"
       "######.\n"
       "#######\n",
       {{760, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {1520, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"track",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/track.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "#####\n"
       "#####\n"
       "#####\n"
       "\n"
       "#.#.#\n"
       "#.#.#\n"
       "#.#.#\n"
       "\n"
       "..#..\n"
       "..#..\n"
       "..#..\n",
       {{4, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {16, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"trefoil",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/trefoil.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       ".###\n"
       "###.\n"
       "###.\n"
       "###.\n"
       "\n"
       "####\n"
       "#...\n"
       "#...\n"
       "....\n"
       "\n"
       "####\n"
       "#...\n"
       "#...\n"
       "....\n"
       "\n"
       "#...\n"
       "#...\n"
       "#...\n"
       "....\n",
       {{2, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {6, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"tugboat",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/tugboat.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "####\n"
       "####\n"
       "####\n"
       "\n"
       "####\n"
       "####\n"
       "####\n"
       "\n"
       "....\n"
       ".##.\n"
       "....\n"
       "\n"
       "....\n"
       "..#.\n"
       "....\n",
       {{658, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {1316, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"tunnel",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/tunnel.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all); also Puzzler (David J. Goodger, puzzler.sourceforge.net) puzzler/puzzles/somacubes.py class SomaTunnel",
       "##.##\n"
       "##.##\n"
       "##.##\n"
       "\n"
       ".#.#.\n"
       ".#.#.\n"
       ".#.#.\n"
       "\n"
       ".###.\n"
       ".###.\n"
       ".###.\n",
       {{13, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {52, CountKind::fixed, "yass tests/test.opt_crn"}, {26, CountKind::rotation, "Puzzler SomaTunnel docstring"}}},
      {"w_wall",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/w_wall.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "....#\n"
       "....#\n"
       "..###\n"
       "..#..\n"
       "###..\n"
       "\n"
       "....#\n"
       "....#\n"
       "..###\n"
       "..#..\n"
       "###..\n"
       "\n"
       "....#\n"
       "....#\n"
       "..###\n"
       "..#..\n"
       "###..\n",
       {{0, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {0, CountKind::fixed, "yass tests/test.opt_crn"}}},
      {"well",
       "yass (Mark R. Rubin, github.com/thanks4opensource/yass): shape figures/well.soma; counts tests/test.opt_cn (unique) and tests/test.opt_crn (all)",
       "###.\n"
       "####\n"
       "###.\n"
       ".#..\n"
       "\n"
       "###.\n"
       "#.#.\n"
       "###.\n"
       "....\n"
       "\n"
       "###.\n"
       "#.#.\n"
       "###.\n"
       "....\n",
       {{160, CountKind::rotation_reflection, "yass tests/test.opt_cn"}, {320, CountKind::fixed, "yass tests/test.opt_crn"}}},
  };
  return data;
}

}  // namespace somaplan::detail
