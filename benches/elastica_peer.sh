#!/bin/sh
# gelsim against PyElastica: makes a venv with pyelastica 1.0.0 (in the cargo target
# folder), builds gelsim, and runs benches/elastica_peer.py (the magnetic cantilever)
# and benches/elastica_swimmer.py (the drag-driven swimmer), keeping their output in
# benches/reports/elastica_peer.txt and elastica_swimmer.txt (about 2 min on 2 cores).
set -eu
cd "$(dirname "$0")/.."
TARGET="${CARGO_TARGET_DIR:-target}"
VENV="$TARGET/elastica-venv"
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
"$VENV/bin/pip" install --quiet pyelastica==1.0.0
cargo build --release --quiet --bin gelsim --example strip_params
for case in peer swimmer; do
    OUT="benches/reports/elastica_$case.txt"
    "$VENV/bin/python" "benches/elastica_$case.py" "$TARGET/release/gelsim" \
        "$TARGET/release/examples/strip_params" > "$OUT"
    cat "$OUT"
done
