#!/usr/bin/env bash
# Planning the default path from Python against the CLI, both release builds, runs interleaved
# in one session (bash scripts/bench_python.sh [RUNS], default 5): the CLI's wall time per
# process (`plan paths/frame.json -o FILE --quiet`) and Python's rp.plan(path) + plan.save(FILE)
# in one interpreter (its start and import not counted); medians and their ratio. Installs the
# package first (scripts/python.sh install) and builds `plan` in release.
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-5}"
case "$runs" in
  ''|*[!0-9]*|0) echo "bench_python: RUNS must be a positive whole number, got '$runs'" >&2; exit 2 ;;
esac
bash scripts/python.sh install > /dev/null
cargo build --release --quiet --bin plan
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
.venv/bin/python - "$runs" "$out" <<'PY'
import statistics, subprocess, sys, time
import redundant_plan as rp

runs, out = int(sys.argv[1]), sys.argv[2]
cli, py = [], []
for i in range(runs):
    t0 = time.perf_counter()
    subprocess.run(["target/release/plan", "paths/frame.json", "-o", f"{out}/cli.json", "--quiet"],
                   check=True, stdout=subprocess.DEVNULL)
    cli.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    plan = rp.plan(rp.Path.from_file("paths/frame.json"))
    plan.save(f"{out}/py-{i}.json")
    py.append(time.perf_counter() - t0)
same = open(f"{out}/cli.json", "rb").read() == open(f"{out}/py-0.json", "rb").read()
m_cli, m_py = statistics.median(cli), statistics.median(py)
print(f"default path, {runs} runs each, interleaved: CLI median {m_cli:.3f} s "
      f"(min {min(cli):.3f}, max {max(cli):.3f}), Python median {m_py:.3f} s "
      f"(min {min(py):.3f}, max {max(py):.3f}); Python / CLI {m_py / m_cli:.3f}; "
      f"plans byte-identical: {same}")
PY
