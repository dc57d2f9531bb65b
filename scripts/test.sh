#!/usr/bin/env bash
# The test suite as CI runs it: installs what the build needs, checks formatting and lints,
# then runs every test (test profile built with optimisation, see Cargo.toml).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo fmt --all -- --check
cargo clippy --all-targets -- -D warnings
cargo test
