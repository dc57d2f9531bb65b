#!/usr/bin/env bash
# The main job on the default path: installs what the build needs, then runs the tool.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo run --release --bin plan -- "$@"
