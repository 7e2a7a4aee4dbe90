#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Regenerates the gallery pictures docs/images/*.png (shown in docs/gallery.md) with vorton-demo.
#   usage: tools/make_gallery.sh [path/to/vorton-demo]        (default: build/demo/vorton-demo)
# Each picture is one frame of an ordinary demo run, copied unchanged, or (docs/images/scenes/) a 2x2
# contact sheet of four such frames. Renders with OSMesa (software), so no display or GPU is needed.
# Needs ffmpeg for the contact sheets. Takes a few minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
demo=${1:-build/demo/vorton-demo}
if [ ! -x "$demo" ]; then
    echo "make_gallery: $demo not found; build it first (cmake --build build --target vorton-demo)" >&2
    exit 2
fi
out=docs/images
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# shot NAME FRAME ARGS...: run the demo into a scratch directory, keep FRAME as docs/images/NAME.png.
shot() {
    local name=$1 frame=$2
    shift 2
    "$demo" --quiet --frames "$tmp/$name" "$@"
    cp "$tmp/$name/$frame" "$out/$name.png"
    echo "$out/$name.png: $(stat -c %s "$out/$name.png") bytes  (vorton-demo $*)"
}

# Vortex ring: vorton path lines (orange) and tracer path lines (blue) after 80 steps, fixed camera.
shot ring-pathlines frame_00001.png --scene ring --size 480x360 --steps 80 --every 80 --camera fixed

# The seed's Figures 4-6: vorton path lines of the ring for three velocity settings, with the RMS jerk.
# The seed's pipeline (--classic: Euler, no remeshing), as in its figures.
shot compare-mollify compare.png --scene ring --size 400x300 --steps 150 --classic \
    --compare direct-vortons,tree-grid:mollify=off,tree-grid:mollify=2

# Large flame (combustion, fire palette from the tracer scalars) after 6 s, fixed camera.
shot large-flame frame_00001.png --scene large-flame --size 480x360 --steps 180 --every 180 --camera fixed

# The default scene: a spinning ball shot into a slab of vortons and tracers, 0.83 s in: the tracer
# path lines swirl around the ball (the spin and the wake ring it punches into the slab).
shot projectile-wake frame_00001.png --scene projectile --size 480x360 --steps 25 --every 25 --camera fixed

# Every built-in scene: a 2x2 contact sheet of four 320x240 frames over the scene's default run (after
# 1/4, 1/2, 3/4 and all of its steps; the initial state is left out, as emitter scenes start empty),
# fixed camera, as docs/images/scenes/NAME.png.
# ffmpeg (tools/setup-debian.sh) tiles the frames and stores the sheet as a palette PNG (about 4x smaller).
if ! command -v ffmpeg > /dev/null; then
    echo "make_gallery: the contact sheets need ffmpeg (Debian: apt-get install ffmpeg)" >&2
    exit 2
fi
mkdir -p "$out/scenes"
sheet() {
    local name=$1 steps every
    # The scene's default run length, at most 300 steps (10 s), so that the sheets render in minutes.
    steps=$(python3 -c "import json; print(min(300, json.load(open('scenes/$name.json')).get('simulation', {}).get('steps', 300)))")
    # The projectiles cross their slab within about a second: their sheets show the first 40 steps.
    case $name in projectile | projectile-spiral) steps=40 ;; esac
    every=$(( (steps + 3) / 4 ))
    "$demo" --quiet --scene "$name" --size 320x240 --camera fixed --steps $(( every * 4 )) --every "$every" \
        --frames "$tmp/$name"
    ffmpeg -loglevel error -y -start_number 1 -i "$tmp/$name/frame_%05d.png" \
        -filter_complex "tile=2x2,split[a][b];[a]palettegen=max_colors=192[p];[b][p]paletteuse=dither=none" \
        -frames:v 1 "$out/scenes/$name.png"
    echo "$out/scenes/$name.png: $(stat -c %s "$out/scenes/$name.png") bytes  (vorton-demo --scene $name" \
        "--size 320x240 --camera fixed --steps $(( every * 4 )) --every $every)"
}
for f in scenes/*.json; do
    sheet "$(basename "$f" .json)"
done
