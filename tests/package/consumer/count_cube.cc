// Counts the fixed-position solutions of the shipped 3x3x3 cube with the installed library.
#include <cstdio>

#include "somaplan/input/library.h"
#include "somaplan/solve/solver.h"

int main() {
  const somaplan::Figure* cube = somaplan::find_figure("cube");
  const somaplan::Puzzle* soma = somaplan::find_puzzle("soma");
  if (!cube || !soma) return 1;
  const somaplan::SolveStats stats = somaplan::solve(
      cube->shape, soma->parts, somaplan::SolveMode::count, {}, nullptr, {});
  std::printf("%llu\n", static_cast<unsigned long long>(stats.solutions));
  return 0;
}
