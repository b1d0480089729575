#!/usr/bin/env bash
# make report: the main job. For now it traces the built-in demo scene with every test;
# the fuzz, benchmark, sweeps and charts join it as they land.
set -euo pipefail
cd "$(dirname "$0")/.."
./build/bin/polyhit info
./build/bin/polyhit demo
