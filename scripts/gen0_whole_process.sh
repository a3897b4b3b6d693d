#!/bin/bash
# Generation 0 of 300,000 discs (W = 600) as a user runs it: the whole `crumble run`
# process with the default output, for two crumble binaries alternated REPEATS times
# (default 3), so that both see the same machine state. Prints wall, user and system
# seconds and the peak RSS of each run (GNU time).
#
#   scripts/gen0_whole_process.sh OLD_CRUMBLE NEW_CRUMBLE [REPEATS]
set -euo pipefail
old=$1 new=$2 repeats=${3:-3}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
echo 'OffLattice(discs: 300000, width: 600.0, mesh: 20.0, generations: 0, seed: 1)' > "$dir/scene.ron"
echo "load average at start: $(cut -d' ' -f1 /proc/loadavg)"
for i in $(seq "$repeats"); do
  for b in "$old" "$new"; do
    rm -rf "$dir/out"
    /usr/bin/time -f "$(basename "$b") wall %e user %U sys %S maxrss_kb %M" \
      "$b" run "$dir/scene.ron" --out "$dir/out" --quiet 2>&1 | tail -1
  done
done
echo "load average at end: $(cut -d' ' -f1 /proc/loadavg)"
