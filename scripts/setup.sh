#!/usr/bin/env bash
# Installs what a fresh Debian 12 machine lacks to build and run deinterleaved-ssao
# headless: Vulkan loader and headers, lavapipe (Vulkan on the CPU) and RADV (whose null
# device compiles shaders without an AMD GPU), the Khronos validation layer, vulkaninfo,
# Xvfb, Chromium (the results page's test), and the C++ toolchain that shaderc's
# from-source build needs. Idempotent: installs only what is missing. Run as root (or with sudo).
set -euo pipefail

packages=(mesa-vulkan-drivers libvulkan1 libvulkan-dev vulkan-validationlayers vulkan-tools
          xvfb xauth libx11-xcb1 libxkbcommon-x11-0 libxcursor1 libxrandr2 libxi6
          cmake ninja-build python3 g++ git pkg-config ca-certificates curl chromium)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
    echo "setup: installing ${missing[*]}"
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO=sudo
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if ! command -v cargo >/dev/null 2>&1; then
    [ -x "$HOME/.cargo/bin/cargo" ] || curl -sSf https://sh.rustup.rs | sh -s -- -y --profile minimal -c rustfmt,clippy
    # shellcheck disable=SC1091
    . "$HOME/.cargo/env"
fi
