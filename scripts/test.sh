#!/usr/bin/env bash
# The whole test suite. Installs what the tests need where it is missing (Debian, as root):
# Mesa's lavapipe, a Vulkan device on the CPU, and llvmpipe for OpenGL (EGL), so the GPU tests
# run on any machine on both backends, and Xvfb,
# the X server the viewer tests start when DISPLAY is unset, and assimp-testmodels, whose glTF 2.0
# samples the glTF tests load.
set -euo pipefail
cd "$(dirname "$0")/.."
missing=()
for pkg in mesa-vulkan-drivers libegl-mesa0 libgl1-mesa-dri xvfb assimp-testmodels; do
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
# The GPU tests of correctness (render, goldens, GPU = CPU reference, NaN/Inf scans,
# change-driven frames: the `[core]` kind of tests/engine) again on llvmpipe through OpenGL,
# the adapter a machine without a Vulkan driver renders on.
WGPU_BACKEND=gl cargo test --test engine -- '[core]'
# The `oidn` feature (Open Image Denoise, off by default): its libraries from the Python package
# index's wheel into a cache folder where missing, then the kernel's own tests and the engine's
# host-pass tests with it, not the whole suite a second time.
OIDN_DIR="$(bash scripts/fetch_oidn.sh)"
export OIDN_DIR
cargo test --workspace --features bounce/oidn --lib host::
cargo test --features oidn --test engine -- host_pass::
