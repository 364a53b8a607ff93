#!/usr/bin/env bash
# The main job on the bundled example (see README.md). Usage: scripts/demo.sh OUT_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/example}
fmcwnet=.venv/bin/fmcwnet
mkdir -p "$out"
echo "fmcwnet demo: outputs in $out"
