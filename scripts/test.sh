#!/usr/bin/env bash
# The test suite as CI runs it: installs what the build needs, checks formatting and lints,
# then runs every test (test profile built with optimisation, see Cargo.toml) with
# cargo-nextest, which runs the tests of every test binary in one pool (cargo test runs the
# binaries one after another, leaving a core idle behind each long test); installed from
# crates.io when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo fmt --all -- --check
cargo clippy --all-targets -- -D warnings
if ! cargo nextest --version > /dev/null 2>&1; then
  echo "test: installing cargo-nextest" >&2
  cargo install cargo-nextest --locked >&2
fi
cargo nextest run
