#!/usr/bin/env bash
# The perturbation success rate per figure (issue 11): for every shipped figure that has a plan,
# the best plan under the default robot, `adept-sim run --perturb N --seed S`, one line per
# figure: "figure built-of-N". Usage: tests/sim/perturb_rates.sh BUILD_DIR [N] [SEED] [FIGURES...]
# (default: every shipped figure; a figure without a plan prints "no plan").
set -u
build=${1:?usage: perturb_rates.sh BUILD_DIR [N] [SEED] [FIGURES...]}
n=${2:-20}
seed=${3:-1}
shift $(( $# < 3 ? $# : 3 ))
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
if [ $# -eq 0 ]; then
  set -- $("$build/bin/somaplan" figures --json |
             python3 -c 'import json,sys; print(" ".join(f["name"] for f in json.load(sys.stdin)["figures"]))')
fi
for f in "$@"; do
  puzzle=$("$build/bin/somaplan" figures "$f" --json |
             python3 -c 'import json,sys; j=json.load(sys.stdin); print((j.get("figures") or [j])[0].get("puzzle","soma"))' 2>/dev/null || echo soma)
  if ! timeout 300 "$build/bin/somaplan" plan --shape "$f" --val2 "$dir/$f.v2" >/dev/null 2>&1; then
    echo "$f no plan"
    continue
  fi
  line=$("$build/bin/adept-sim" run "$dir/$f.v2" --puzzle "$puzzle" --perturb "$n" --seed "$seed" 2>"$dir/err" |
           grep '^Perturbed runs:')
  built=$(echo "$line" | awk '{print $3}')
  echo "$f ${built:-0}-of-$n $(head -c 160 "$dir/err" | tr '\n' ' ')"
done
