#!/usr/bin/env bash
# Measures how close the default pipeline's indirect light comes to the whole-map gather on each
# scene named (default: every shipped scene with indirect light), after 1 and after 32 frames,
# at each size (default 320x180), and prints one Markdown table row per scene and size:
#   | scene | size | 1 frame: relative RMSE, mean ratio | 32 frames: relative RMSE, mean ratio |
# The reference is `--pipeline pipelines/rsm.ron --set rsm.sampler=whole` (slow: the whole map
# per pixel), sampled at each pixel's centre; so the frames are too (`taa.enabled=false`): the
# default's jittered frames average each pixel's footprint, which differs from the centre's value
# along every silhouette (docs/antialiasing.md), and would count as error. Usage: scripts/converge_scenes.sh [-s WxH]... [SCENE.ron]...
# Needs a built `bounce` (BOUNCE=path, default target/release/bounce); keeps its EXRs in
# $CONVERGE_DIR (default a temporary folder).
set -euo pipefail
cd "$(dirname "$0")/.."
bounce="${BOUNCE:-target/release/bounce}"
sizes=()
while getopts "s:" opt; do
    case "$opt" in
        s) sizes+=("$OPTARG") ;;
        *) exit 2 ;;
    esac
done
shift $((OPTIND - 1))
[ ${#sizes[@]} -gt 0 ] || sizes=(320x180)
scenes=("$@")
if [ ${#scenes[@]} -eq 0 ]; then
    # The closed box is dark inside (its light cannot enter) and no_light has none: no indirect
    # light to compare.
    for s in assets/scenes/*.ron; do
        case "$s" in */cornell_box_closed.ron | */no_light.ron) ;; *) scenes+=("$s") ;; esac
    done
fi
dir="${CONVERGE_DIR:-$(mktemp -d)}"
mkdir -p "$dir"

# "RMSE%, ratio" of TEST against REF, from `bounce compare`'s line.
measure() {
    "$bounce" compare "$1" "$2" |
        sed -n 's/^relative RMSE [0-9.]* (\([0-9.]*%\)), mean ratio \([0-9.]*\),.*/\1, \2/p'
}

for size in "${sizes[@]}"; do
    for scene in "${scenes[@]}"; do
        name="$(basename "$scene" .ron)"
        base="$dir/$name-$size"
        [ -f "$base-ref.exr" ] || "$bounce" render --scene "$scene" --pipeline pipelines/rsm.ron \
            --set rsm.sampler=whole --size "$size" --view indirect --out "$base-ref.exr" >/dev/null 2>>"$dir/log"
        row="| $name | $size |"
        for n in 1 32; do
            "$bounce" render --scene "$scene" --size "$size" --frames "$n" --view indirect \
                --set taa.enabled=false --out "$base-$n.exr" >/dev/null 2>>"$dir/log"
            row="$row $(measure "$base-$n.exr" "$base-ref.exr") |"
        done
        echo "$row"
    done
done
