#!/usr/bin/env bash
# The test suite as CI runs it: installs what the build needs, checks formatting, builds the
# tests, checks the lints (the Python package's crate too), then runs every test (test
# profile built with optimisation, see Cargo.toml): they are one binary (tests/suite/main.rs; the library and the binaries keep no
# unit tests, so they are built once), so that one pool of test threads keeps both cores busy.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# a build from clean (CI's) gains nothing from incremental compilation and spends time saving
# its state: without it the test build takes 4:49 of CPU instead of 6:16 (measured from clean)
export CARGO_INCREMENTAL=0
cargo fmt --all -- --check
# the lints after the test build, in its profile: clippy then reuses its build scripts and
# proc-macros (38 s instead of 70 s from clean, measured on a clean clone). Not clippy-driver as
# the build's own compiler (one compilation less): it builds without MIR optimisation and
# without the debug checks of raw-pointer dereferences, which the MuJoCo binding's FFI wants.
cargo test --no-run
cargo clippy --workspace --all-targets --profile test -- -D warnings
cargo test
# the Python package: pytest on the module built beside the tests' build
bash scripts/python.sh test
