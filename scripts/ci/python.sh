#!/usr/bin/env bash
# The Python package: installed from the repository with the README's one
# command, in a fresh venv, then its tests (python/tests), which compare its runs, sweeps
# and analyses with the command line's and send a real SIGINT to a run.
set -euo pipefail
cd "$(dirname "$0")/../.."
target="${CARGO_TARGET_DIR:-target}"
# The command line the tests compare against: the test profile's binary, which `cargo test`
# (run before this in .ci/run) has built already.
cargo build --profile test --bin crumble 2>&1 | tail -n 1
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
python3 -m venv "$work/venv"
# The README's command (pip's build isolation fetches maturin; numpy and pandas come as
# dependencies), plus what the tests and the example need.
"$work/venv/bin/pip" install --quiet --disable-pip-version-check ./python pytest matplotlib
# The README's example, on its small sweep (about 20 s on 2 cores): it must run as written.
repo="$PWD"
(cd "$work" && "$work/venv/bin/python" "$repo/examples/python/fig2_height.py" --out "$work/fig2" --jobs 2 \
    | tail -n 4)
test -s "$work/fig2/fig2_height.png"
CRUMBLE_BIN="$target/debug/crumble" "$work/venv/bin/pytest" -q -p no:cacheprovider python/tests
