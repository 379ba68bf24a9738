#!/bin/sh
# gelsim against PyElastica on the magnetic cantilever: makes a venv with pyelastica 1.0.0
# (in the cargo target folder), builds gelsim, runs benches/elastica_peer.py and keeps its
# output in benches/reports/elastica_peer.txt (about 2 min on 2 cores).
set -eu
cd "$(dirname "$0")/.."
TARGET="${CARGO_TARGET_DIR:-target}"
VENV="$TARGET/elastica-venv"
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
"$VENV/bin/pip" install --quiet pyelastica==1.0.0
cargo build --release --quiet --bin gelsim --example strip_params
OUT=benches/reports/elastica_peer.txt
"$VENV/bin/python" benches/elastica_peer.py "$TARGET/release/gelsim" \
    "$TARGET/release/examples/strip_params" > "$OUT"
cat "$OUT"
