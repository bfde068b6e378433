#!/usr/bin/env bash
# Every GPU measurement the docs quote, in one run, on a machine with a Vulkan driver and
# no Rust toolchain (build the release binary elsewhere and bring it):
#
#   bash scripts/gpu.sh BINARY SCENES OUT [PHASE ...]
#
# BINARY  a release build of deinterleaved-ssao (BASELINE=another build for the A/B phase)
# SCENES  the folder that holds sibenik/sibenik.gltf (../shared/scenes)
# OUT     where the results go: OUT/gpu-results.tar.gz, one .txt/.json/.csv per phase
#         (repacked after every phase), and OUT/gpu.log, everything the run printed
# PHASE   any of: info strategies estimators variants presets frontier indirect farside msaa
#         stats gbuffer validate reference ab (default: all of them, in that order)
#
# DEBS=DIR unpacks the Debian packages in DIR (the Vulkan loader, the validation layer)
# into / first, for a machine that has the GPU driver but not the loader. Each phase runs
# under its own time limit (PHASE_LIMIT seconds, default 240) and the whole run under
# TOTAL_LIMIT (default 540), so one slow phase still leaves the others' results.
set -uo pipefail

bin="$(realpath "$1")"
scenes="$(realpath "$2")"
out="$(realpath -m "$3")"
shift 3
phases=("$@")
((${#phases[@]})) || phases=(info strategies estimators variants presets frontier indirect farside msaa stats gbuffer validate reference ab)
phase_limit="${PHASE_LIMIT:-240}"
deadline=$((SECONDS + ${TOTAL_LIMIT:-540}))
mkdir -p "$out"
results="$(mktemp -d)"
exec > >(tee -a "$out/gpu.log") 2>&1

if [ -n "${DEBS:-}" ]; then
    for f in "$DEBS"/*.deb; do dpkg -x "$f" /; done
    ldconfig
fi
# Some NVIDIA installs ship their ICD outside the loader's search path.
for icd in /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json /etc/vulkan/icd.d/nvidia_icd.json; do
    if [ -z "${VK_DRIVER_FILES:-}" ] && [ -f "$icd" ]; then export VK_DRIVER_FILES="$icd"; fi
done
egl=/usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json
[ -f "$egl" ] && export __EGL_VENDOR_LIBRARY_FILENAMES="$egl"

pack() {
    tar czf "$out/gpu-results.tar.gz.part" -C "$results" . && mv "$out/gpu-results.tar.gz.part" "$out/gpu-results.tar.gz"
}

S=(--scene "$scenes/sibenik/sibenik.gltf" --eye 27,9,-2 --target -6,2,1 --fov 45)
ALL_MODES=full,random,mixed-res,mip,deinterleaved-2x2,deinterleaved

# Runs one phase's command under the time limits, its output to NAME.txt, then repacks.
run() {
    local name="$1"
    shift
    local start=$SECONDS limit=$((deadline - SECONDS - 5))
    ((limit > phase_limit)) && limit=$phase_limit
    if ((limit < 10)); then
        echo "== $name: not run, the run's time is up" | tee "$results/$name.txt"
        return
    fi
    echo "== $name: $*" | tee "$results/$name.txt"
    timeout "$limit" "$@" >>"$results/$name.txt" 2>&1
    local rc=$?
    echo "== $name: exit $rc after $((SECONDS - start)) s (limit $limit s)" | tee -a "$results/$name.txt"
    pack
}

# An array, not a shell function: `timeout` runs programs, and a function's name is not one.
bench=("$bin" bench "${S[@]}")

phase_info() {
    run info bash -c "nvidia-smi --query-gpu=name,driver_version,clocks.sm,clocks.max.sm,memory.total --format=csv 2>&1; \
        vulkaninfo --summary 2>&1 | head -60; \"$bin\" --version"
}

# Every cache strategy x backend x size x radius (docs/strategies.md).
phase_strategies() {
    run strategies "${bench[@]}" --modes "$ALL_MODES" --backends raster,raster-layered,compute \
        --sizes 1920x1080,3840x2160 --radii 0.5,1,2,4 --warmup 10 --frames 40 --no-layer-times --counters \
        --json "$results/strategies.json" --csv "$results/strategies.csv" --plot "$results/strategies.svg"
}

# The MSAA x mode table at 1080p (docs/benchmarks.md).
phase_msaa() {
    run msaa "${bench[@]}" --modes full,deinterleaved --backends raster,compute --sizes 1920x1080 \
        --msaa 1,2,4,8 --msaa-ao per-sample,sample0 --warmup 10 --frames 60 --no-layer-times \
        --json "$results/msaa.json" --csv "$results/msaa.csv"
}

# G-buffer normals against reconstructed ones.
phase_gbuffer() {
    run gbuffer "${bench[@]}" --modes full,deinterleaved --backends raster,compute --sizes 1920x1080,3840x2160 \
        --normals gbuffer --warmup 10 --frames 60 --json "$results/gbuffer.json" --csv "$results/gbuffer.csv"
}

# What the driver compiled, every pipeline of every mode and backend (and, where the build
# has them, every estimator and shader variant), with the 4K times beside it.
phase_stats() {
    run stats "${bench[@]}" --modes "$ALL_MODES" --backends raster,raster-layered,compute,compute-per-layer \
        --sizes 3840x2160 --warmup 10 --frames 60 --pipeline-stats --json "$results/stats.json"
    if "$bin" --help | grep -q shader-stats; then
        run shader-stats "$bin" shader-stats --json "$results/shader-stats.json"
        run shader-stats-variant "$bin" shader-stats --variant texel-centre+layer-position --json "$results/shader-stats-variant.json"
        if "$bin" bench --list-variants | grep -qx select-centre; then
            run shader-stats-select-centre "$bin" shader-stats --variant select-centre --json "$results/shader-stats-select-centre.json"
        fi
    fi
}

# Every preset, full-resolution against deinterleaved: the cost of each quality level and
# of its history pass (docs/quality.md).
phase_presets() {
    if ! "$bin" bench --help | grep -q -- '--preset'; then
        echo "presets: this build has none; skipped" | tee "$results/presets.txt"
        return
    fi
    local p
    for p in low medium high ultra; do
        run "preset-$p" "${bench[@]}" --preset "$p" --modes full,deinterleaved --backends raster,compute \
            --sizes 1920x1080,3840x2160 --warmup 10 --frames 40 --no-layer-times --json "$results/preset-$p.json"
    done
}

# The presets' shapes on this card (docs/quality.md, "The frontier on a GPU"): GTAO, and
# the bitmask with each pixel's far side, at slices x steps under the high preset's jitter
# and history, full against deinterleaved, compute.
phase_frontier() {
    if ! "$bin" --help | grep -q -- '--far-side'; then
        echo "frontier: this build reads no far side; skipped" | tee "$results/frontier.txt"
        return
    fi
    local args=(--preset high --modes full,deinterleaved --backends compute --sizes 1920x1080,3840x2160
        --warmup 10 --frames 40 --no-layer-times)
    local shape
    for shape in ${SHAPES:-1x4 2x3 2x5 2x8 4x5 4x8}; do
        local slices="${shape%x*}" steps="${shape#*x}"
        run "frontier-gtao-$shape" "${bench[@]}" "${args[@]}" --estimators gtao --slices "$slices" --steps "$steps" \
            --json "$results/frontier-gtao-$shape.json"
        run "frontier-bitmask-$shape" "$bin" --far-side bench "${S[@]}" "${args[@]}" --estimators bitmask \
            --slices "$slices" --steps "$steps" --json "$results/frontier-bitmask-$shape.json"
    done
}

# The bitmask at the high preset's shape with and without the bounce it gathers (both under
# the lit view), the disk AO and GTAO's high preset beside it, full-resolution against
# deinterleaved on the raster backend (docs/quality.md, "One bounce, deinterleaved").
phase_indirect() {
    if ! "$bin" bench --help | grep -q -- '--indirect'; then
        echo "indirect: this build gathers no bounce; skipped" | tee "$results/indirect.txt"
        return
    fi
    local common=(--modes full,deinterleaved --backends raster --sizes 1920x1080,3840x2160 --warmup 10 --frames 40 --no-layer-times)
    run indirect-disk "${bench[@]}" --estimators disk "${common[@]}" --json "$results/indirect-disk.json"
    run indirect-gtao "${bench[@]}" --lit --preset high --estimators gtao,bitmask "${common[@]}" --json "$results/indirect-ao.json"
    run indirect "${bench[@]}" --indirect --preset high --estimators bitmask "${common[@]}" --json "$results/indirect.json"
}

# The bitmask at the high preset's shape with and without each pixel's far side (the
# renderer's back faces, --far-side), alternated twice on the same warm card, and every mode
# and backend with the far side under validation (docs/quality.md, "Thickness measured").
phase_farside() {
    if ! "$bin" --help | grep -q -- '--far-side'; then
        echo "farside: this build reads no far side; skipped" | tee "$results/farside.txt"
        return
    fi
    local args=(--preset high --estimators bitmask --modes full,deinterleaved --backends raster,compute
        --sizes 1920x1080,3840x2160 --warmup 10 --frames 40 --no-layer-times)
    local round
    for round in 1 2; do
        run "farside-off-$round" "${bench[@]}" "${args[@]}" --json "$results/farside-off-$round.json"
        run "farside-on-$round" "$bin" --far-side bench "${S[@]}" "${args[@]}" --json "$results/farside-on-$round.json"
    done
    run farside-validate "$bin" --validate --far-side bench "${S[@]}" --estimators bitmask --modes "$ALL_MODES" \
        --backends raster,raster-layered,compute,compute-per-layer --sizes 641x359 --warmup 2 --frames 3
}

# Validation and synchronization validation on this driver.
phase_validate() {
    run validate "$bin" --validate bench "${S[@]}" --modes "$ALL_MODES" \
        --backends raster,raster-layered,compute,compute-per-layer --sizes 641x359,1920x1080 --warmup 2 --frames 3
}

# Both estimators (where the binary has them).
phase_estimators() {
    if ! "$bin" bench --help | grep -q -- '--estimators'; then
        echo "estimators: this build has one estimator; skipped" | tee "$results/estimators.txt"
        return
    fi
    run estimators "${bench[@]}" --estimators disk,gtao --modes full,deinterleaved --backends raster,compute \
        --sizes 1920x1080,3840x2160 --warmup 10 --frames 60 --json "$results/estimators.json" --csv "$results/estimators.csv"
}

# Each arithmetic variant against the default, alternating, at 4K and 1080p (where the
# binary has them).
phase_variants() {
    if ! "$bin" bench --help | grep -q -- '--variants'; then
        echo "variants: this build has none; skipped" | tee "$results/variants.txt"
        return
    fi
    local list=default,select-centre,texel-centre+layer-position,texel-centre+layer-position+select-centre,pass-workgroups
    run variants "${bench[@]}" --variants "$list" --estimators disk,gtao --modes deinterleaved --backends raster,compute \
        --sizes 1920x1080,3840x2160 --warmup 10 --frames 80 --json "$results/variants.json" --csv "$results/variants.csv"
}

# The reference tests on this GPU, one test per process (some drivers allow a process only
# so many instances). TESTS=DIR holds the test binaries, built where the sources are, with
# the sources at /work/main and the shared scenes at /work/shared/scenes as they expect.
phase_reference() {
    if [ -z "${TESTS:-}" ]; then
        echo "reference: no TESTS binaries given; skipped" | tee "$results/reference.txt"
        return
    fi
    local name t
    for t in "$TESTS"/*; do
        name="$(basename "$t")"
        for test in $("$t" --list 2>/dev/null | sed -n 's/: test$//p'); do
            run "test-$name-$test" env DSSAO_TEST_DEVICE="${DSSAO_TEST_DEVICE:-NVIDIA}" "$t" --exact "$test" --test-threads 1
        done
    done
}

# This build against BASELINE, alternated twice, at 4K (both on the same warm card).
phase_ab() {
    if [ -z "${BASELINE:-}" ]; then
        echo "ab: no BASELINE binary given; skipped" | tee "$results/ab.txt"
        return
    fi
    local args=(--modes full,deinterleaved --backends raster,compute --sizes 3840x2160 --warmup 10 --frames 80)
    for round in 1 2; do
        run "ab-baseline-$round" "$BASELINE" bench "${S[@]}" "${args[@]}"
        run "ab-new-$round" "${bench[@]}" "${args[@]}"
    done
}

for p in "${phases[@]}"; do
    "phase_$p"
done
