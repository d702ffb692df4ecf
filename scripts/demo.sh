#!/usr/bin/env bash
# The main job: sets up a fresh Debian 12 machine, builds rwtacho and runs the demo on the embedded
# default configuration (a simulated wheel with a hidden effect, the flight core counting it, the
# analysis naming the effect and the error falling, with plots in out/demo/plots).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset host-release >/dev/null
cmake --build --preset host-release -j "$jobs" --target rwtacho
exec build/host-release/src/cli/rwtacho demo --out out/demo "$@"
