#!/usr/bin/env bash
# Installs what is missing, builds silosense and runs the demo on its embedded default scenario.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
out=${1:-$root/out/demo}
"$root/build/bin/silosense" demo --out "$out"
