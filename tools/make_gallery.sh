#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Regenerates the gallery pictures docs/images/*.png (shown in docs/gallery.md) with vorton-demo.
#   usage: tools/make_gallery.sh [path/to/vorton-demo]        (default: build/demo/vorton-demo)
# Each picture is one frame of an ordinary demo run, copied unchanged. Renders with OSMesa (software),
# so no display or GPU is needed. Takes a few minutes on 2 cores.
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
shot compare-mollify compare.png --scene ring --size 400x300 --steps 150 \
    --compare direct-vortons,tree-grid:mollify=off,tree-grid:mollify=2

# Large flame (combustion, fire palette from the tracer scalars) after 6 s, fixed camera.
shot large-flame frame_00001.png --scene large-flame --size 480x360 --steps 180 --every 180 --camera fixed

# The default scene: a spinning ball shot into a slab of vortons and tracers, 0.83 s in: the tracer
# path lines swirl around the ball (the spin and the wake ring it punches into the slab).
shot projectile-wake frame_00001.png --scene projectile --size 480x360 --steps 25 --every 25 --camera fixed

# Optional: an animated GIF of the ring when ffmpeg is installed (not committed; never required).
if command -v ffmpeg > /dev/null; then
    "$demo" --quiet --frames "$tmp/anim" --scene ring --size 320x240 --steps 150 --every 2
    ffmpeg -loglevel error -y -framerate 15 -i "$tmp/anim/frame_%05d.png" \
        -vf "split[a][b];[a]palettegen[p];[b][p]paletteuse" "$tmp/ring.gif"
    cp "$tmp/ring.gif" build/ring.gif 2> /dev/null && echo "build/ring.gif (animated, not committed)"
fi
