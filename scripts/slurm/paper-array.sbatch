#!/bin/bash
# The paper's two sweeps as a SLURM job array, one run of each sweep per task
# (docs/cluster.md). Submit from the repository's root:
#
#   sbatch scripts/slurm/paper-array.sbatch
#   sbatch --dependency=afterok:<job id> --wrap "crumble analyse $SCRATCH/paper"
#
# Task K of M runs `crumble sweep --shard K/M` of each sweep file into one shared
# directory; M tasks cover each sweep exactly once. A task killed or cancelled is simply
# resubmitted (`sbatch --array=K scripts/slurm/paper-array.sbatch`, with the same
# CRUMBLE_TASKS): its finished runs are skipped and its unfinished run continues from its
# checkpoint.
#
# Parameters (environment variables, exported to the job by sbatch's default
# --export=ALL), with their defaults for the paper's sweeps:
#   CRUMBLE          the crumble binary                        (crumble, from PATH)
#   CRUMBLE_SWEEPS   the sweep files, space-separated          (scenes/reproduce_lattice_paper.ron
#                                                              scenes/reproduce_offlattice_paper.ron)
#   CRUMBLE_OUT      the sweep directory, shared by the tasks  ($SCRATCH/paper)
#   CRUMBLE_TASKS    M, the number of slices; keep --array=0-(M-1)  (30)
#   CRUMBLE_JOBS     runs at once within a task                (1)
# scripts/slurm/ci-test.sh runs this file on a tiny sweep under a single-node SLURM.
#
#SBATCH --job-name=crumble-paper
#SBATCH --array=0-29            # M = 30 tasks: 0 .. M-1 (one run each for 5 meshes x 6 seeds)
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G                # peak memory per run: results/lattice_paper_scale.md (2^26 lattice), results/offlattice_bench.md (10^6 discs)
#SBATCH --time=02:00:00
set -euo pipefail
CRUMBLE=${CRUMBLE:-crumble}
CRUMBLE_SWEEPS=${CRUMBLE_SWEEPS:-scenes/reproduce_lattice_paper.ron scenes/reproduce_offlattice_paper.ron}
CRUMBLE_OUT=${CRUMBLE_OUT:-${SCRATCH:?set CRUMBLE_OUT or SCRATCH}/paper}
M=${CRUMBLE_TASKS:-30}
K=${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=0-$((M - 1))}
if (( K >= M )); then
    echo "task $K of an array of CRUMBLE_TASKS=$M slices: --array must run 0..$((M - 1))" >&2
    exit 1
fi
for sweep in $CRUMBLE_SWEEPS; do
    # exec-less: on SIGTERM (scancel, the time limit) crumble checkpoints its run and
    # exits 143, and with `set -e` the task stops there with that code.
    "$CRUMBLE" sweep "$sweep" --out "$CRUMBLE_OUT" --jobs "${CRUMBLE_JOBS:-1}" --shard "$K/$M"
done
