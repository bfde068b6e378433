#!/usr/bin/env bash
# The test suite: set up, then every test on lavapipe with the Khronos validation layer
# and synchronization validation on. Any validation message fails a test; so does the
# absence of a Vulkan device. The `fault-injection` feature lets the tests make Vulkan
# calls fail on demand (a release build has no such switch).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
. scripts/env.sh
export DSSAO_TEST_DEVICE="${DSSAO_TEST_DEVICE:-llvmpipe}"
cargo test --release --locked --features fault-injection "$@"
