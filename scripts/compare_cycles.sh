#!/bin/bash
# The cycles of one scene run by two crumble binaries (or one binary on two thread counts),
# alternated REPEATS times (default 3) so that both see the same machine state: the summary's `generation_seconds` (the
# cycles' wall time, generation 0 excluded) and the process's user seconds per run, and
# whether the two wrote the same packings, fragment masses and generation rows (the
# timing column left out). Writes a Markdown report to OUT with the stamp (the commit, the
# machine's load at the start and the end).
#
#   scripts/compare_cycles.sh OLD_CRUMBLE NEW_CRUMBLE OUT 'SCENE_RON' [REPEATS] [THREADS]
# THREADS: the `--threads` of both (default 1), or OLD:NEW (e.g. 1:2) for each its own.
set -euo pipefail
old=$1 new=$2 out=$3 scene=$4 repeats=${5:-3} threads=${6:-1}
t_old=${threads%%:*} t_new=${threads##*:}
cd "$(dirname "$0")/.."
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
echo "$scene" > "$dir/scene.ron"
commit=$(git rev-parse --short=12 HEAD)$(git diff --quiet HEAD -- src Cargo.toml || echo +uncommitted)
load0=$(cut -d' ' -f1 /proc/loadavg)
rows="" g_old="" g_new=""
for i in $(seq "$repeats"); do
  for which in old new; do
    if [ $which = old ]; then b=$old t=$t_old; else b=$new t=$t_new; fi
    o="$dir/out_$which"
    rm -rf "$o"
    user=$( { /usr/bin/time -f "%U" "$b" run "$dir/scene.ron" --out "$o" --quiet --threads "$t" > /dev/null; } 2>&1 | tail -1)
    g=$(grep -h '"generation_seconds"' "$o/summary.json" | sed 's/.*: *//; s/,$//')
    rows+="| $i | \`$b\` | $t | $(printf '%.3f' "$g") | $user |"$'\n'
    eval "g_$which+=\" $g\""
  done
done
same=yes
a="$dir/out_old" b="$dir/out_new"
for f in $(cd "$a" && ls packing_*.csv fragment_masses.csv); do
  cmp -s "$a/$f" "$b/$f" || same="no ($f differs)"
done
# generations.csv without its `seconds` column.
col=$(head -1 "$a/generations.csv" | tr ',' '\n' | grep -n '^seconds$' | cut -d: -f1)
cmp -s <(cut -d, -f"$col" --complement "$a/generations.csv") <(cut -d, -f"$col" --complement "$b/generations.csv") || same="no (generations.csv differs)"
load1=$(cut -d' ' -f1 /proc/loadavg)
{
  echo "# The cycles of one scene by two crumble binaries"
  echo
  echo "Written by \`scripts/compare_cycles.sh $old $new $out '$scene' $repeats $threads\`. Stamp: crumble commit \`$commit\` (the script's checkout), machine with $(nproc) cores, load average (1 min) $load0 at the start and $load1 at the end. The old ran the scene on $t_old thread(s), the new on $t_new, alternated $repeats times."
  echo
  echo "Same output (packings, fragment masses, generation rows without their timing column): **$same**."
  echo
  echo "| repeat | binary | threads | cycles wall s (\`generation_seconds\`) | process user s |"
  echo "|---:|---|---:|---:|---:|"
  printf '%s' "$rows"
  echo
  med() { tr ' ' '\n' | grep . | sort -g | awk '{a[NR]=$1} END{print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
  mo=$(echo "$g_old" | med) mn=$(echo "$g_new" | med)
  echo "Median cycles wall: old $(printf '%.3f' "$mo") s, new $(printf '%.3f' "$mn") s; old / new = **$(printf "%.3f" "$(echo "scale=6; $mo / $mn" | bc)")**."
} > "$out"
cat "$out"
