#!/usr/bin/env bash
# The whole test suite. Installs what the tests need where it is missing (Debian, as root):
# Mesa's lavapipe, a Vulkan device on the CPU, so the GPU tests run on any machine, and Xvfb,
# the X server the viewer tests start when DISPLAY is unset.
set -euo pipefail
cd "$(dirname "$0")/.."
missing=()
for pkg in mesa-vulkan-drivers xvfb; do
    dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "installing ${missing[*]}"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
fi
# A missing adapter fails the GPU tests instead of skipping them.
export BOUNCE_REQUIRE_GPU="${BOUNCE_REQUIRE_GPU:-1}"
# lavapipe through Vulkan; Mesa only warns without a runtime directory.
export WGPU_BACKEND="${WGPU_BACKEND:-vulkan}"
if [ -z "${XDG_RUNTIME_DIR:-}" ]; then
    XDG_RUNTIME_DIR="$(mktemp -d)"
    export XDG_RUNTIME_DIR
fi
cargo clippy --workspace --all-targets -- -D warnings
cargo test --workspace
