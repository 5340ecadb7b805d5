#!/usr/bin/env bash
# README command 1: installs what is missing, builds build/bin/lucent, and
# renders the demo scene to demo.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
cmake --preset release
cmake --build --preset release
MESA_GLES_VERSION_OVERRIDE=2.0 build/bin/lucent render assets/scenes/demo.json -o demo.png \
  --stats demo-stats.json
echo "setup: wrote demo.png (stats in demo-stats.json)"
