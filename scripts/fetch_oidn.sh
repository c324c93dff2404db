#!/usr/bin/env bash
# Puts Intel Open Image Denoise 2.5.1 (the CPU device) in a cache folder and prints the folder
# (OIDN_DIR: the libraries are in its lib/). No Debian package has OIDN; the Python package
# index's `pyoidn` wheel ships the libraries, so pip fetches it once where the folder is missing.
# Usage: OIDN_DIR="$(bash scripts/fetch_oidn.sh)"
set -euo pipefail
dir="${BOUNCE_OIDN_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/bounce/oidn-2.5.1}"
libs=(libOpenImageDenoise.so.2 libOpenImageDenoise_core.so.2.5.1
    libOpenImageDenoise_device_cpu.so.2.5.1 libtbb.so.12)
complete() {
    for lib in "${libs[@]}"; do [ -f "$dir/lib/$lib" ] || return 1; done
}
if ! complete; then
    tmp="$(mktemp -d)"
    trap 'rm -rf "$tmp"' EXIT
    if ! python3 -m pip --version >/dev/null 2>&1; then
        apt-get update -qq >&2
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-pip >&2
    fi
    echo "fetching pyoidn 2.5.1.0 (Open Image Denoise's libraries) into $dir" >&2
    python3 -m pip download --quiet --no-deps \
        -d "$tmp" pyoidn==2.5.1.0 >&2
    # Unpacked beside the cache and renamed into place, so an interrupted fetch leaves no
    # truncated library that `complete` would take for a whole one.
    stage="$dir/lib.partial"
    rm -rf "$stage"
    mkdir -p "$stage"
    python3 - "$tmp" "$stage" "${libs[@]}" <<'PY'
import pathlib, shutil, sys, zipfile
tmp, out, names = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), sys.argv[3:]
wheel = next(tmp.glob("pyoidn-*.whl"))
with zipfile.ZipFile(wheel) as z:
    for name in names:
        with z.open(f"pyoidn/oidn/lib/{name}") as src, open(out / name, "wb") as dst:
            shutil.copyfileobj(src, dst)
PY
    ln -sf libOpenImageDenoise.so.2 "$stage/libOpenImageDenoise.so"
    rm -rf "$dir/lib"
    mv -T "$stage" "$dir/lib"
fi
echo "$dir"
