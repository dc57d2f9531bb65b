#!/usr/bin/env bash
# The test suite as CI runs it: installs what the build needs, checks formatting, builds the
# tests with the lints checked (the Python package's crate too), then runs every test (test
# profile built with optimisation, see Cargo.toml): they are one binary (tests/suite/main.rs; the library and the binaries keep no
# unit tests, so they are built once), so that one pool of test threads keeps both cores busy.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# a build from clean (CI's) gains nothing from incremental compilation and spends time saving
# its state: without it the test build takes 4:49 of CPU instead of 6:16 (measured from clean)
export CARGO_INCREMENTAL=0
cargo fmt --all -- --check
# the lints in the build itself: clippy-driver compiles the workspace's crates (the lints and
# the warnings denied), so they are not compiled a second time for `cargo clippy
# --all-targets -- -D warnings` (the same lints; 1 min 7 s of CI on a clean clone)
RUSTC_WORKSPACE_WRAPPER="$(rustup which clippy-driver 2>/dev/null || command -v clippy-driver)"
export RUSTC_WORKSPACE_WRAPPER RUSTFLAGS="-D warnings"
cargo test --no-run --all-targets
cargo test
# the Python package: pytest on the module built beside the tests' build (linted the same way)
bash scripts/python.sh test
