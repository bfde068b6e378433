#!/usr/bin/env bash
# Renders every mode x backend x view at two odd sizes on the default scene and on Sibenik
# (when ../shared/scenes is beside the checkout) and prints one SHA-256 per PNG, so that two
# builds can be shown to draw exactly the same pictures:
#   bash scripts/png-hashes.sh [BINARY] > hashes.txt
# BINARY defaults to the release build; MODES, BACKENDS, SHOWS and SIZES override the lists, and
# OPTIONS adds option sets, separated by '|' (e.g. OPTIONS='--msaa 4|--normals gbuffer'), each
# rendered over the whole list as well.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/env.sh
bin="${1:-$CARGO_TARGET_DIR/release/deinterleaved-ssao}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
modes="${MODES:-full deinterleaved}"
backends="${BACKENDS:-raster compute compute-per-layer}"
shows="${SHOWS:-ao composite diff depth normals}"
IFS='|' read -r -a option_sets <<<"|${OPTIONS:-}"
scenes=("scenes/colonnade.gltf|")
sibenik=../shared/scenes/sibenik/sibenik.gltf
[ -f "$sibenik" ] && scenes+=("$sibenik|--eye 27,9,-2 --target -6,2,1 --fov 45")
for entry in "${scenes[@]}"; do
    scene="${entry%%|*}"; camera="${entry#*|}"
    for options in "${option_sets[@]}"; do for size in ${SIZES:-333x187 641x359}; do
        for mode in $modes; do for backend in $backends; do for show in $shows; do
            png="$out/x.png"
            # shellcheck disable=SC2086
            "$bin" render --scene "$scene" $camera --size "$size" --mode "$mode" --backend "$backend" --show "$show" \
                $options --output "$png" >/dev/null
            echo "$(sha256sum < "$png" | cut -c1-16) $(basename "$scene") $size $mode $backend $show${options:+ $options}"
        done; done; done
    done; done
done
