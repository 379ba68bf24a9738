#!/bin/sh
# Regenerate the sample recordings (run from anywhere; needs cargo). Re-run it whenever the
# model changes so that `gelsim resim recordings/*.mcap` (and tests/resim.rs) pass again.
set -eu
cd "$(dirname "$0")/.."
cargo build --quiet
GELSIM="${CARGO_TARGET_DIR:-target}/debug/gelsim"
rm -f recordings/walker_floor_lit.mcap recordings/swimmer_lit.mcap
"$GELSIM" run launch_configs/walker_floor_lit.yaml --duration 15 --record recordings/walker_floor_lit.mcap
"$GELSIM" run launch_configs/swimmer_lit.yaml --duration 10 --record recordings/swimmer_lit.mcap
"$GELSIM" resim recordings/walker_floor_lit.mcap
"$GELSIM" resim recordings/swimmer_lit.mcap
