#!/usr/bin/env bash
# Renders every picture of README.md and docs/ with the command written under it, into
# docs/images/. Needs a built `bounce` (BOUNCE=path, default target/release/bounce), ImageMagick's
# `montage` for the tiled pictures, and Xvfb for the viewer's screenshot. Look at each one after.
set -euo pipefail
cd "$(dirname "$0")/.."
bounce="${BOUNCE:-target/release/bounce}"
out=docs/images
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# README: the default render (pipelines/converge.ron, 32 accumulated frames) and the seed's.
"$bounce" render --out "$out/bounce.png"
"$bounce" render --pipeline pipelines/rsm.ron --out "$out/seed.png"
# README: the VPLs' visibility off and on, final and indirect light at +2 EV; the bunny in the box.
"$bounce" render --out "$out/occlusion_off.png"
"$bounce" render --set rsm.occlusion=true --out "$out/occlusion_on.png"
"$bounce" render --view indirect --set display.exposure=2 --out "$out/occlusion_off_indirect.png"
"$bounce" render --view indirect --set display.exposure=2 --set rsm.occlusion=true \
    --out "$out/occlusion_on_indirect.png"
"$bounce" render --scene assets/scenes/cornell_box_bunny.ron --out "$out/cornell_box_bunny.png"
# README: the point-lit closed box with one bounce and with three.
"$bounce" render --scene assets/scenes/cornell_box_point_closed.ron --size 640x360 \
    --out "$out/bounces_1.png"
"$bounce" render --scene assets/scenes/cornell_box_point_closed.ron --size 640x360 \
    --set rsm.bounces=3 --out "$out/bounces_3.png"
# docs/converging.md: what the filter and the grid's edges change, indirect light at +2 EV.
"$bounce" render --size 640x360 --view indirect --set display.exposure=2 --out "$tmp/c-default.png"
"$bounce" render --size 640x360 --view indirect --set display.exposure=2 \
    --set denoise.enabled=false --out "$tmp/c-nofilter.png"
"$bounce" render --size 640x360 --view indirect --set display.exposure=2 --frames 1 \
    --out "$tmp/c-one.png"
"$bounce" render --size 640x360 --view indirect --set display.exposure=2 \
    --pipeline pipelines/rsm.ron --out "$tmp/c-seed.png"
montage "$tmp/c-seed.png" "$tmp/c-one.png" "$tmp/c-nofilter.png" "$tmp/c-default.png" -tile 2x \
    -geometry +2+2 -background black "$out/converging.png"

# docs/cli.md: the debug views, three rows of three (the last tile empty).
views=(albedo normal position rsm-flux rsm-normal rsm-position direct indirect)
for v in "${views[@]}"; do
    exposure=()
    [ "$v" = indirect ] && exposure=(--set display.exposure=5)
    "$bounce" render --size 320x180 --view "$v" "${exposure[@]}" --out "$tmp/$v.png"
done
tiles=()
for v in "${views[@]}"; do tiles+=("$tmp/$v.png"); done
montage "${tiles[@]}" -tile 3x -geometry +2+2 -background black "$out/debug_views.png"

# docs/rendering.md: the spot- and point-lit box, final, direct, and indirect at +4 EV.
for kind in spot point; do
    scene="assets/scenes/cornell_box_$kind.ron"
    "$bounce" render --scene "$scene" --size 400x300 --out "$tmp/$kind-final.png"
    "$bounce" render --scene "$scene" --size 400x300 --view direct --out "$tmp/$kind-direct.png"
    "$bounce" render --scene "$scene" --size 400x300 --view indirect --set display.exposure=5 \
        --out "$tmp/$kind-indirect.png"
    montage "$tmp/$kind-final.png" "$tmp/$kind-direct.png" "$tmp/$kind-indirect.png" -tile 3x \
        -geometry +2+2 -background black "$out/lights_$kind.png"
done

# docs/scenes.md: the rooms beyond the box, the default render and its indirect light.
for room in skylight_interior occluder_room long_room_spot; do
    "$bounce" render --scene "assets/scenes/$room.ron" --size 640x360 --frames 32 \
        --out "$out/$room.png"
    "$bounce" render --scene "assets/scenes/$room.ron" --size 640x360 --frames 32 \
        --view indirect --out "$out/${room}_indirect.png"
done

# docs/staging.md: the Stanford bunny on the default floor (where the shared models are).
bunny=../shared/data/models/stanford-bunny.obj
if [ -f "$bunny" ]; then
    "$bounce" render --scene "$bunny" --size 640x360 --out "$out/staged_bunny.png"
fi

# docs/cli.md: the viewer under a virtual X server.
if [ -z "${DISPLAY:-}" ]; then
    Xvfb :97 -screen 0 1280x1200x24 >/dev/null 2>&1 &
    xvfb=$!
    trap 'kill $xvfb 2>/dev/null; rm -rf "$tmp"' EXIT
    export DISPLAY=:97
    sleep 1
fi
"$bounce" view --size 1280x1200 --frames 40 --screenshot "$out/viewer.png" --no-watch
# docs/scenes.md: the viewer's Objects section, the bunny lifted off the floor.
"$bounce" view --scene assets/scenes/cornell_box_bunny.ron --size 1280x1000 --frames 40 \
    --script "2:move=bunny:437,150,131" --screenshot "$out/viewer_objects.png" --no-watch
echo "wrote the pictures in $out; look at each one"
