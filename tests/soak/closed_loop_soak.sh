#!/usr/bin/env bash
# Closed-loop soak of the service's default planner: every walk of the real suite (maps, tracks and the crowd)
# on many seeds nobody tuned on, with the baseline beside it. Fails on any contact with an obstacle or any answer
# without a goal, in any family. The quality figures are printed, not judged: they are the report's to judge.
# Usage: tests/soak/closed_loop_soak.sh [--seeds N] [--first-seed S] [--jobs J]   (see tests/soak/README.md)
#        tests/soak/closed_loop_soak.sh --judge RUNS.CSV   (the verdict on an earlier run's CSV, no run)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${FA_BUILD_DIR:-$root/build}
sim=${FA_SIM:-$build/examples/sim/fa-sim}
suite=$root/examples/scenarios/real/suite.yaml
out=${SOAK_OUT:-$build/soak-report}
seeds=100 first=1000 jobs=$(nproc) judge=
while [ $# -gt 0 ]; do
  case $1 in
    --seeds) seeds=$2; shift 2 ;;
    --first-seed) first=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --judge) judge=$2; shift 2 ;;
    *) echo "closed_loop_soak: unknown argument $1" >&2; exit 2 ;;
  esac
done
default=$(sed -n 's/^default: *\([a-z_0-9]*\).*/\1/p' "$suite")
[ -n "$default" ] || { echo "closed_loop_soak: no default in $suite" >&2; exit 2; }
csv=$judge
if [ -z "$csv" ]; then
  [ -x "$sim" ] || { echo "closed_loop_soak: $sim is not built (scripts/build.sh)" >&2; exit 2; }
  mkdir -p "$out"
  csv=$out/runs.csv
  echo "closed_loop_soak: $default, seeds $first-$((first + seeds - 1)), every walk of $suite"
  "$sim" closed-loop "$suite" --methods "$default" --first-seed "$first" --seeds "$seeds" --jobs "$jobs" \
    --bound-cells 0 --csv "$csv" > "$out/summary.md"
fi
# One line per family and method from the per-run CSV (columns found by name), then the verdict on the default.
awk -F, -v def="$default" '
  NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
  {
    f = $col["family"]; m = $col["method"]; k = f " " m
    if (!(f in seen_f)) { seen_f[f] = 1; fams[++nf] = f }
    if (!(m in seen_m)) { seen_m[m] = 1; meths[++nm] = m }
    runs[k]++; steps[k] += $col["steps"]; band[k] += $col["share_in_band"] * $col["steps"]
    lost[k] += $col["lost"]; keep[k] += $col["lost_keepable"]
    contacts[k] += $col["collisions"]; nogoal[k] += $col["no_goal"]
    if (m == def && $col["collisions"] + $col["no_goal"] > 0) {
      bad_c += $col["collisions"]; bad_n += $col["no_goal"]
      print "  " f " " $col["scenario"] " seed " $col["seed"] ": " $col["collisions"] " contact(s), " \
        $col["no_goal"] " answer(s) without a goal"
    }
  }
  END {
    printf "%-8s %-12s %6s %9s %14s %9s %8s\n", "family", "method", "runs", "at 1-2 m", "lost (keep.)", "contacts", "no-goal"
    for (i = 1; i <= nf; ++i) for (j = 1; j <= nm; ++j) { k = fams[i] " " meths[j]; if (!(k in runs)) continue
      printf "%-8s %-12s %6d %8.1f%% %8d (%3d) %9d %8d\n", fams[i], meths[j], runs[k], 100 * band[k] / steps[k],
        lost[k], keep[k], contacts[k], nogoal[k] }
    if (NR < 2 || !(def in seen_m)) { printf "closed_loop_soak: FAIL: no run of %s in the CSV\n", def; exit 1 }
    if (bad_c + bad_n > 0) {
      printf "closed_loop_soak: FAIL: %s had %d contact(s) and %d answer(s) without a goal\n", def, bad_c, bad_n
      exit 1
    }
    printf "closed_loop_soak: PASS: %s had no contact and always a goal\n", def
  }' "$csv"
