#!/usr/bin/env bash
# The main job on the default path: installs what the build needs, plans paths/frame.json and
# simulates the plan in MuJoCo (results/plan.json, results/plan/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo run --release --bin sim -- "$@"
