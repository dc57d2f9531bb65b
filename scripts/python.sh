#!/usr/bin/env bash
# The Python package (python/: PyO3, built by maturin) in the project's virtual environment
# .venv (numpy and pytest, and maturin to install, from PyPI; made with Debian's python3-venv, which
# scripts/setup.sh installs):
#   bash scripts/python.sh install   pip install ./python into .venv (a release build)
#   bash scripts/python.sh test      the module built in the test profile beside cargo test's
#                                    build (sharing it), then pytest python/tests
# Then `.venv/bin/python -c "import redundant_plan"`, or `source .venv/bin/activate`.
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-}"
case "$mode" in
  install|test) ;;
  *) echo "usage: bash scripts/python.sh install|test" >&2; exit 2 ;;
esac
bash scripts/setup.sh
if [ ! -x .venv/bin/python ]; then
  /usr/bin/env python3 -m venv .venv
fi
# the tests build the module with cargo: maturin only to install
tools=("numpy>=2" "pytest>=7")
[ "$mode" = install ] && tools+=("maturin>=1.7,<2")
.venv/bin/python -m pip install --quiet --disable-pip-version-check "${tools[@]}"
if [ "$mode" = install ]; then
  .venv/bin/python -m pip install --quiet --disable-pip-version-check ./python
  .venv/bin/python -c "import redundant_plan; print('installed', redundant_plan.__file__)"
  exit 0
fi
# `maturin develop --profile test` would build a test harness, not the module: cargo builds
# the module in the test profile (cargo test's artifacts reused) and it is put beside the
# package's Python files, ahead of any installed copy on the path
# the CLI binaries the tests compare with, in the same profile (a `cargo build` leaves
# unoptimised ones at the same place)
cargo build --quiet --bins --profile test
cargo build --quiet -p redundant-plan-python --profile test
cp target/debug/lib_native.so python/redundant_plan/_native.abi3.so
PYTHONPATH=python .venv/bin/python -m pytest -q -p no:cacheprovider python/tests
