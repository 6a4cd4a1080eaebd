#!/usr/bin/env bash
# The README's screenshot of the rerun viewer on a walking recording, on a machine without a GPU:
# rerun renders with Vulkan on Mesa's llvmpipe inside Xvfb and saves the frame itself
# (--screenshot-to; grabbing the X window gives black with software Vulkan).
# Needs: apt-get install xvfb mesa-vulkan-drivers imagemagick. About 90 s here.
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d)
biped-sim run flat --seconds 12 --rrd "$work/flat.rrd" --quiet || [ $? -eq 1 ]  # 1: too short for 2 m
Xvfb :97 -screen 0 1600x900x24 -nolisten tcp > "$work/xvfb.log" 2>&1 &
xvfb=$!
trap 'kill $xvfb' EXIT
sleep 2
DISPLAY=:97 HOME="$work" timeout 300 rerun --port auto --threads 1 --window-size 1600x900 \
    --screenshot-to "$work/shot.png" "$work/flat.rrd" > "$work/rerun.log" 2>&1
convert "$work/shot.png" -filter Lanczos -resize 1600x900 -strip -colors 256 PNG8:docs/rerun_viewer.png
echo "wrote docs/rerun_viewer.png"
