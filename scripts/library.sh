#!/usr/bin/env bash
# The library as another renderer depends on it (`default-features = false`): built alone,
# with none of the program's crates among its dependencies, linted, documented with
# warnings denied, and its example (its own device, no allocator) run under the Khronos
# validation layer with synchronization validation, on lavapipe.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
. scripts/env.sh
app_crates='^(winit|ash-window|egui|egui-winit|egui-ash-renderer|egui_plot|plotters|gltf|obvhs|clap|indicatif|serde_json|image|anyhow|env_logger|rayon) '
deps="$(cargo tree --locked --no-default-features -e normal --prefix none | sed 's/ (\*)//' | sort -u)"
if grep -E "$app_crates" <<<"$deps"; then
    echo "library.sh: the library alone depends on the program's crates above" >&2
    exit 1
fi
echo "library.sh: the library alone has $(wc -l <<<"$deps") crates in its tree (itself included)"
cargo clippy --release --locked --no-default-features --lib --examples -- -D warnings
# Everything a library user can reach is documented.
RUSTDOCFLAGS="-D warnings -D missing_docs" cargo doc --release --locked --no-deps --no-default-features
# No safe entry point waits on the application's queues or device: the only waits left in
# the library are the creation's (an unsafe fn) and the program's own device's.
if grep -n "wait_idle()" src/api/*.rs; then
    echo "library.sh: the library API waits on the device or a queue" >&2
    exit 1
fi
cargo build --release --locked --no-default-features --example minimal
# Fault injection is the tests' (the `fault-injection` feature): the library alone reads
# no environment to fail its calls.
if grep -q DSSAO_FAIL_VULKAN_CALL "$CARGO_TARGET_DIR/release/examples/minimal"; then
    echo "library.sh: the library alone still reads DSSAO_FAIL_VULKAN_CALL" >&2
    exit 1
fi
VK_ICD_FILENAMES="${VK_ICD_FILENAMES:-/usr/share/vulkan/icd.d/lvp_icd.x86_64.json}" \
    "$CARGO_TARGET_DIR/release/examples/minimal" --validate --size 161x97 --output "${TMPDIR:-/tmp}/minimal-ao.pgm"
