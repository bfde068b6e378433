#!/usr/bin/env bash
# The main job: set up, build, and benchmark both AO modes on the default scene,
# printing per-pass GPU times. Extra arguments go to `bench` (e.g. --sizes 1920x1080).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
. scripts/env.sh
cargo build --release --locked
mkdir -p results
exec "$CARGO_TARGET_DIR/release/deinterleaved-ssao" bench --sizes 1280x720 --warmup 10 --frames 50 \
    --json results/bench.json --csv results/bench.csv "$@"
