# Sourced by the scripts: one target directory per machine, outside the checkout, so the
# slow from-source build of shaderc happens once per machine, not once per clone.
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/deinterleaved-ssao/target}"
[ -f "$HOME/.cargo/env" ] && . "$HOME/.cargo/env"
true
