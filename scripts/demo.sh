#!/usr/bin/env bash
# The main job on the bundled example (see README.md). Usage: scripts/demo.sh [OUT_DIR]
#  1. calibration: simulate a calibration flight of the bundled 3-radar network and calibrate it
#     (batch method), printing the corrections against the truth and writing the report figure,
#     then the paper's method on the same plots;
#  2. detection: simulate one frame of the small radar with two drones and detect them;
#  3. the network: 40 s of recordings of the triangle's three sector radars (friend drone, two
#     intruders), detected, calibrated and fused with Stone Soup; map.png before vs after.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/example}
fmcwnet=.venv/bin/fmcwnet
mkdir -p "$out"

echo "== calibration (Nowak 2019): data/example/network.json"
$fmcwnet simulate-flight --layout data/example/network.json --seed 1 -o "$out/flight"
$fmcwnet calibrate "$out/flight/sites.csv" "$out/flight/plots.csv" -o "$out/flight/corrections.json" \
  --plot "$out/flight/report.png" --truth "$out/flight/truth.json"
echo "-- the paper's per-epoch method on the same plots, for comparison:"
$fmcwnet calibrate "$out/flight/sites.csv" "$out/flight/plots.csv" --method paper --truth "$out/flight/truth.json"

echo
echo "== detection (Choi 2018): data/radars/small.json, two drones"
$fmcwnet simulate-frame --radar data/radars/small.json --target 80,10,4.2,-5 --target 130,-15,-6.5,-5 \
  --seed 5 -o "$out/frame.npy"
$fmcwnet detect "$out/frame.npy" --radar data/radars/small.json -o "$out/detections.json" \
  --plot "$out/maps.png"

echo
echo "== the network: triangle, 3 sector radars, friend drone + 2 intruders, 40 s at 2 frames/s"
$fmcwnet simulate-network --layout triangle --duration-s 40 --intruders 2 --seed 3 -o "$out/network/recordings"
$fmcwnet network "$out/network/recordings" -o "$out/network" --drone-track "$out/network/recordings/friend_gnss.csv"
echo "-- the map (sites, sectors, fused tracks before vs after calibration, truth): $out/network/map.png"

echo
echo "outputs in $out/"
