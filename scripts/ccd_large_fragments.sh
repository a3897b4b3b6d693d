#!/bin/bash
# Two settings of the rigid-body dynamics where CCD costs: large fragments (l = 80 on a
# packing 160 radii wide, two portions across). By default CCD on (A, the reference) and
# off (B); A and B may be any `settling: Dynamics(...)` values. One sedimentation of 16,000 discs by the
# default dynamics is made first and every run starts from it (read back, bonded at the
# dynamics' contact tolerance), so the runs differ only in their release draws (the seed)
# and in the setting. Per run: the bulk solid fraction, the mean fragment mass and the mean surface
# height averaged over the last half of the generations, the step-capped and overlapping
# fragments, and the cycles' wall time; mean ± standard error over the seeds, and the
# paired difference B − A over its standard error (Δ). Writes a Markdown report to OUT.
#
#   scripts/ccd_large_fragments.sh OUT [SEEDS (default 5)] [GENERATIONS (default 6)] [A] [B]
# CRUMBLE: a crumble built with --features dynamics (default: builds target/release).
set -euo pipefail
out=$1 seeds=${2:-5} gens=${3:-6}
set_a=${4:-'Dynamics(friction: 0.5, ccd: true)'} set_b=${5:-'Dynamics(friction: 0.5, ccd: false)'}
cd "$(dirname "$0")/.."
if [ -z "${CRUMBLE:-}" ]; then
  cargo build --release --quiet --features dynamics
  CRUMBLE=${CARGO_TARGET_DIR:-target}/release/crumble
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
commit=$(git rev-parse --short=12 HEAD)$(git diff --quiet HEAD -- src Cargo.toml || echo +uncommitted)
load0=$(cut -d' ' -f1 /proc/loadavg)
echo 'OffLattice(discs: 16000, width: 160.0, mesh: 80.0, generations: 0, seed: 1, settling: Dynamics(friction: 0.5))' > "$dir/sed.ron"
"$CRUMBLE" run "$dir/sed.ron" --out "$dir/sed" --quiet --threads 1 > /dev/null
for s in $(seq "$seeds"); do
  for c in a b; do
    if [ $c = a ]; then setting=$set_a; else setting=$set_b; fi
    echo "OffLattice(width: 160.0, mesh: 80.0, generations: $gens, seed: $s, initial: Import(path: \"$dir/sed/packing_0000.csv\", format: Csv, overlap_tolerance: 0.1, bond_gap: 0.02), settling: $setting, output: (pictures: false))" > "$dir/r_${s}_$c.ron"
    "$CRUMBLE" run "$dir/r_${s}_$c.ron" --out "$dir/o_${s}_$c" --quiet --threads 1 > /dev/null 2> "$dir/err" || { cat "$dir/err" >&2; exit 1; }
  done
done
python3 - "$dir" "$seeds" "$gens" "$out" "$commit" "$load0" "$CRUMBLE" "$set_a" "$set_b" <<'PY'
import csv, math, sys
d, seeds, gens, out, commit, load0, exe, A, B = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5], sys.argv[6], sys.argv[7], sys.argv[8], sys.argv[9]
first = gens // 2 + 1
def stats(path):
    rows = list(csv.DictReader(open(path)))
    late = [r for r in rows if int(r["generation"]) >= first]
    cyc = [r for r in rows if int(r["generation"]) >= 1]
    frags = sum(int(r["fragments"]) for r in cyc)
    m = lambda k: sum(float(r[k]) for r in late) / len(late)
    return {"φ_bulk": m("solid_fraction_bulk"), "mean fragment mass": m("mean_fragment_mass"),
            "height": m("height_mean_surface"),
            "step-capped share": sum(int(r["step_cap"]) for r in cyc) / frags,
            "overlapping share": sum(int(r["violations"]) for r in cyc) / frags,
            "cycles wall s": sum(float(r["seconds"]) for r in cyc)}
runs = {c: [stats(f"{d}/o_{s}_{c}/generations.csv") for s in range(1, seeds + 1)] for c in ("a", "b")}
def ms(v):
    n = len(v); m = sum(v) / n
    se = math.sqrt(sum((x - m) ** 2 for x in v) / max(n - 1, 1) / n)
    return m, se
keys = list(runs["a"][0].keys())
load1 = open("/proc/loadavg").read().split()[0]
with open(out, "w") as f:
    f.write("# Two dynamics settings on large fragments\n\n")
    f.write(f"Written by `scripts/ccd_large_fragments.sh {out} {seeds} {gens} '{A}' '{B}'` (crumble `{exe}`). Stamp: crumble commit `{commit}` (the script's checkout), machine with 2 cores, load average (1 min) {load0} at the start and {load1} at the end; each run on one thread, one after the other.\n\n")
    f.write(f"System: one dynamics sedimentation of 16,000 discs (W = 160, seed 1) read back, then {gens} generations at l = 80 (two portions across; fragments of several hundred discs) by A = `{A}` (the reference) and B = `{B}`, seeds 1–{seeds}. Statistics: φ_bulk, fragment mass and height averaged over generations {first}–{gens}; the shares over the fragments of generations 1–{gens}. Δ: the mean over seeds of the paired difference (B − A) over its standard error.\n\n")
    f.write("| statistic | A | B | Δ |\n|---|---:|---:|---:|\n")
    for k in keys:
        a = [r[k] for r in runs["a"]]; b = [r[k] for r in runs["b"]]
        (ma, sa), (mb, sb) = ms(a), ms(b)
        diff = [y - x for x, y in zip(a, b)]
        md, sd = ms(diff)
        delta = md / sd if sd > 0 else float("nan")
        f.write(f"| {k} | {ma:.4f} ± {sa:.4f} | {mb:.4f} ± {sb:.4f} | {delta:+.1f} |\n")
    ta = sum(r["cycles wall s"] for r in runs["a"]); tb = sum(r["cycles wall s"] for r in runs["b"])
    f.write(f"\nCycles' wall time, all seeds: A {ta:.1f} s, B {tb:.1f} s: A / B = **{ta / tb:.1f}**.\n")
print(open(out).read())
PY
