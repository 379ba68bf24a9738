#!/bin/sh
# Regenerate the work–precision reports in benches/reports/ (table .md, .csv, plot .svg)
# for the default lit walker, the lit swimmer and the magnetic cantilever. Run from
# anywhere; release build; a few minutes on 2 cores. Real-time factors are sim time per
# CPU second of the stepping thread, so they hold for one core even on a shared machine.
set -eu
cd "$(dirname "$0")/.."
cargo build --release --quiet
GELSIM="${CARGO_TARGET_DIR:-target}/release/gelsim"
OUT=benches/reports
# The walker over its full 60 s: over 20 s its errors differ by up to 5 points (the
# first cycles still carry the start).
"$GELSIM" bench launch_configs/walker_floor_lit.yaml --out-dir "$OUT"
"$GELSIM" bench launch_configs/swimmer_lit.yaml --out-dir "$OUT"
"$GELSIM" bench launch_configs/cantilever_elastica.yaml --out-dir "$OUT"
