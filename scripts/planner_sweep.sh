#!/usr/bin/env bash
# How the planner fares over a family of nearby problems, not one: Trajectory 2
# (Path 2, theta 0 -> pi, i_c 150 mm, eta_lim 15 mm, IC and EC, Lp, k 1e-3) for
# 4, 6 and 8 containers at five fill heights (79 .. 81 mm). SLSQP's path through a
# long plan (its stops, the tightenings, the restarts) changes with the last bits
# of the problem, so one problem's solve time says little; this prints every row
# (t_end, solve seconds, the model of the plan returned) and, per container count
# and in all, the mean and largest solve time, the solves above 2 s and the
# problems without a plan.
#
# --volumes: Trajectory Volumes 2 instead (the same tray and limits, the path
# free through spheres of radius 50 mm at the eight corners of the reconstructed
# Path 2, thesis_path2_volumes() in host_tools/planner/planner_thesis_paths.cpp),
# at fill heights 79, 80 and 81 mm; solve is the path search plus the plan on the
# path found, as `slosh plan` prints it.
#
# --points: Trajectory Points 2 (the same, with the eight corners as waypoints,
# radius 0), at the same three fill heights.
#
# usage: scripts/planner_sweep.sh [--volumes|--points] [SLOSH_BINARY]   (default build/host/bin/slosh)
set -euo pipefail
cd "$(dirname "$0")/.."
volumes=0
bin=build/host/bin/slosh
for a in "$@"; do
  if [ "$a" = "--volumes" ]; then volumes=1; radius=0.05
  elif [ "$a" = "--points" ]; then volumes=1; radius=0
  else bin=$a; fi
done
[ -x "$bin" ] || { cmake --preset host && cmake --build --preset host; bin=build/host/bin/slosh; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '%-4s %-8s %-10s %-10s %s\n' n_c height t_end_s solve_s model
rows="$out/rows"
: > "$rows"
heights="0.079 0.0795 0.08 0.0805 0.081"
path=(--path thesis-path2)
if [ "$volumes" = 1 ]; then
  heights="0.079 0.08 0.081"
  corners="0,0 0.2,0 0.2,0.2 0.4,0.2 0.4,0 0.6,0 0.6,0.2 0.8,0.2"
  {
    printf '{"start": [0, 0, 0], "end": [0.8, 0.2, 0], "volumes": ['
    sep=""
    for c in $corners; do
      printf '%s{"centre": [%s, 0.3], "radius": %s}' "$sep" "$c" "$radius"
      sep=", "
    done
    printf ']}\n'
  } > "$out/volumes.json"
  path=(--path way-volumes --way-volumes "$out/volumes.json")
fi
for n in 4 6 8; do
  for h in $heights; do
    log="$out/log"
    if "$bin" plan "${path[@]}" --containers "$n" --spacing 0.15 --theta-end-deg 180 --eta-max 0.015 \
         --height "$h" --out-dir "$out/plan" > "$log" 2>&1; then
      t=$(sed -nE 's/^t_end = ([0-9.]+) s.*/\1/p' "$log")
      s=$(sed -nE 's/^t_end = .* solve ([0-9.]+) s.*/\1/p' "$log")
      if [ "$volumes" = 1 ]; then  # the path search, then the plan on the path found
        search=$(sed -nE 's/^way-volumes: path search [0-9]+ evaluations, ([0-9.]+) s.*/\1/p' "$log")
        s=$(awk -v a="$search" -v b="$s" 'BEGIN { printf "%.3f", a + b }')
      fi
      if grep -q "searched and planned with the pmd model" "$log"; then m="pmd (the Lp starting law did not verify: PMD search)"
      elif grep -q "moved on by a joint stage" "$log"; then m="pmd (PMD stage of the path search)"
      elif grep -q "planned with the pmd model" "$log"; then m="pmd (the Lp plan did not verify)"
      else m=lp; fi
    else
      t=-; s=-; m="no plan: $(grep -m1 'error' "$log" | cut -c1-60)"
    fi
    printf '%-4s %-8s %-10s %-10s %s\n' "$n" "$h" "$t" "$s" "$m"
    echo "$n $t $s" >> "$rows"
  done
done
echo
awk 'function line(name, k, sum, mx, over, fail) {
       printf "%-8s solves %2d  mean %.2f s  largest %.2f s  above 2 s: %d  no plan: %d\n", name, k, k ? sum / k : 0, mx, over, fail }
     { if ($2 == "-") { fail[$1]++; F++; next }
       k[$1]++; sum[$1] += $3; if ($3 > mx[$1]) mx[$1] = $3; if ($3 > 2) over[$1]++
       K++; S += $3; if ($3 > M) M = $3; if ($3 > 2) O++ }
     END { for (n = 4; n <= 8; n += 2) line(n " cont.", k[n], sum[n], mx[n], over[n], fail[n])
           line("all", K, S, M, O, F) }' "$rows"
