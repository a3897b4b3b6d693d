#!/usr/bin/env bash
# Sampling profile (perf) of crumble at 10^6 discs: generation 0 (the sedimentation and its
# snapshot) and the cycles at l = 20 and l = 160 (started from that generation 0 read back,
# so the cycles' profile holds no sedimentation; it holds the reading of that packing, named
# in its inclusive list), on PROFILE_THREADS threads (default 1), the default output.
# Writes OUT (default results/profile.md): per case the command, the wall time, and the
# functions by their own share of the samples (`perf report --no-children`), then by
# their inclusive share (children counted), with the stamp (commit, machine load).
#   scripts/profile.sh [OUT]
# Needs `perf` (Debian: linux-perf) and kernel.perf_event_paranoid <= 2.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/profile.md}
discs=${PROFILE_DISCS:-1000000}
width=${PROFILE_WIDTH:-4000.0}
cycles=${PROFILE_GENERATIONS:-6}
threads=${PROFILE_THREADS:-1}
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-target}
cargo build --release --quiet
bin=$CARGO_TARGET_DIR/release/crumble
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
load() { cut -d' ' -f1 /proc/loadavg; }
commit=$(git rev-parse --short=12 HEAD)$(git diff --quiet HEAD -- src Cargo.toml || echo +uncommitted)
load0=$(load)
md=$work/profile.md
{
  echo "# Where the time goes: a sampling profile at $discs discs"
  echo
  echo "Written by \`scripts/profile.sh $out\` (perf record -F 99 --call-graph dwarf, $threads thread(s), release build with debug info; PROFILE_DISCS=$discs, PROFILE_WIDTH=$width, PROFILE_GENERATIONS=$cycles, PROFILE_THREADS=$threads). Stamp: crumble commit \`$commit\`, machine with $(nproc) cores, load average (1 min) $load0 at the start; the end's is under the last case. Shares are of the samples of the crumble process (all its threads); a loaded machine slows every function alike to first order, so shares move less than times."
  echo
} > "$md"
profile() { # name, scene, extra args
  local name=$1 scene=$2
  shift 2
  echo "$scene" > "$work/$name.ron"
  local t0 t1
  t0=$(date +%s.%N)
  if ! perf record -q -F 99 --call-graph dwarf,16384 -o "$work/$name.data" -- "$bin" run "$work/$name.ron" --out "$work/$name" --quiet --threads "$threads" "$@" > /dev/null 2> "$work/$name.err"; then
    echo "scripts/profile.sh: case $name failed:" >&2
    cat "$work/$name.err" >&2
    exit 1
  fi
  t1=$(date +%s.%N)
  {
    echo "## $name"
    echo
    echo "Scene: \`$scene\`; \`crumble run SCENE --out DIR --quiet --threads $threads\`, wall $(echo "$t1 - $t0" | bc) s under perf, load $(load) at its end."
    echo
    if [ "$threads" -gt 1 ]; then
      echo "Share of the samples per thread (TID:command; the lowest TID is the process's main thread, the others the pool's):"
      echo
      echo '```'
      perf report -i "$work/$name.data" --no-children --stdio -g none --sort pid --percent-limit 0.5 2>/dev/null | grep -v '^#' | grep -v '^$' | sed 's/ *$//'
      echo '```'
      echo
    fi
    echo "Own share (self time) of the functions above 0.5 %:"
    echo
    echo '```'
    perf report -i "$work/$name.data" --no-children --stdio -g none --sort symbol --percent-limit 0.5 2>/dev/null | grep -v '^#' | grep -v '^$' | sed 's/ *- *- *$//; s/ *$//'
    echo '```'
    echo
    echo "Inclusive share (the function and what it calls; crumble's own functions) above 3 %, then own share:"
    echo
    echo '```'
    perf report -i "$work/$name.data" --children --stdio -g none --sort symbol --percent-limit 3 2>/dev/null | grep -v '^#' | grep -v '^$' | grep 'crumble::' | grep -v 'crumble::main\|crumble::cli::' | sed 's/ *- *- *$//; s/ *$//'
    echo '```'
    echo
  } >> "$md"
}
profile generation_0 "OffLattice(discs: $discs, width: $width, mesh: 20.0, generations: 0)"
packing=$work/generation_0/packing_0000.csv
profile cycles_l20 "OffLattice(width: $width, mesh: 20.0, generations: $cycles, initial: File(\"$packing\"))"
profile cycles_l160 "OffLattice(width: $width, mesh: 160.0, generations: $cycles, initial: File(\"$packing\"))"
mkdir -p "$(dirname "$out")"
cp "$md" "$out.tmp" && mv "$out.tmp" "$out"
echo "wrote $out"
