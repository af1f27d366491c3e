#!/usr/bin/env bash
# Renders the pictures that the issues' closing notes refer to, into out/figures/:
# the atrium (trace and reference), the Cornell boxes, the conference room, a frame of
# --mode fixed next to its ray-traced counterpart, an AQM heat map, and frame 37 in the
# default hybrid, the paper's filter, one sample per pixel and the reference.
# Usage: tools/make-figures.sh   (after tools/setup.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
w=build/tools/walkthrough
out=out/figures
mkdir -p "$out" build/conference
$w render --quiet --mode trace --filter none --frames 0 --out "$out/atrium_trace_%04d.png"
$w render --quiet --frames 0 --mode reference --out "$out/atrium_reference_%04d.png"
$w render --quiet --scene cornell --frames 0 --out "$out/cornell_%04d.png"
if [ -d ../shared/scenes ]; then
  $w render --quiet --scene ../shared/scenes/cornell-box/CornellBox-Sphere.obj --frames 0 --out "$out/cornell_sphere_%04d.png"
  [ -f build/conference/conference.obj ] || (cd build/conference && cmake -E tar xf ../../../shared/scenes/conference.zip)
  $w render --quiet --scene build/conference/conference.obj --scale 0.003 --frames 0 --out "$out/conference_%04d.png"
fi
# A derived frame (keyframes 0 and 25) beside a trace of the same camera.
$w render --quiet --mode fixed --frames 12 --out "$out/atrium_fixed_%04d.png"
$w render --quiet --mode trace --filter none --frames 12 --out "$out/atrium_trace_%04d.png"
ffmpeg -loglevel error -y -i "$out/atrium_fixed_0012.png" -i "$out/atrium_trace_0012.png" -filter_complex hstack \
  "$out/atrium_fixed_vs_trace_0012.png"
# The AQM of a 1-sample frame against the reference, with the frame's own velocities.
$w render --quiet --mode trace --filter none --frames 0-1 --float --out "$out/atrium_trace_%04d.exr"
$w render --quiet --frames 0 --mode reference --float --out "$out/atrium_reference_%04d.exr"
$w aqm "$out/atrium_reference_0000.exr" "$out/atrium_trace_0000.exr" --flow "$out/atrium_trace_0000.exr" \
  --out "$out/aqm_heat_reference_vs_trace_0000.png"
# Frame 37 at 640x480 (issue 16): the default hybrid, the paper's filter, one sample per
# pixel and the reference; the glass sphere and the torus enlarged 2x, in that order
# (left to right, top to bottom).
for m in "hybrid coverage" "hybrid paper" "trace none" "reference coverage"; do
  set -- $m
  $w render --quiet --mode "$1" --filter "$2" --frames 37 --size 640x480 --out "$out/atrium37_$1_$2_%04d.png"
done
crop="crop=240:140:170:170,scale=480:280:flags=neighbor"
ffmpeg -loglevel error -y -i "$out/atrium37_hybrid_coverage_0037.png" -i "$out/atrium37_hybrid_paper_0037.png" \
  -i "$out/atrium37_trace_none_0037.png" -i "$out/atrium37_reference_coverage_0037.png" \
  -filter_complex "[0]$crop[a];[1]$crop[b];[2]$crop[c];[3]$crop[d];[a][b]hstack[t];[c][d]hstack[u];[t][u]vstack" \
  "$out/atrium37_crops.png"
ls -1 "$out"
