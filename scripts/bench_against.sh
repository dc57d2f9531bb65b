#!/usr/bin/env bash
# Planning time of this checkout against an earlier commit, measured in one run:
#   bash scripts/bench_against.sh REV [RUNS] [PATH]
# builds REV's release `plan` in a worktree under target/bench-against/, then runs both
# binaries interleaved (old, new, old, new, ...) RUNS times (default 5) per method on PATH
# (default paths/frame.json, the Table I arm), and prints each method's median wall time, the
# ratio new / old and whether both planned the same speed.
set -euo pipefail
cd "$(dirname "$0")/.."
rev="${1:?usage: bash scripts/bench_against.sh REV [RUNS] [PATH]}"
runs="${2:-5}"
path="${3:-paths/frame.json}"
root=$(pwd)
work="$root/target/bench-against/$rev"
if [ ! -x "$work/target/release/plan" ]; then
  rm -rf "$work"
  git worktree add --detach "$work" "$rev" > /dev/null
  (cd "$work" && cargo build --release --quiet --bin plan)
fi
cargo build --release --quiet --bin plan
old="$work/target/release/plan"
new="$root/target/release/plan"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# one timed plan: prints "seconds speed"
timed() {
  local bin=$1 method=$2 out=$3
  local t0 t1
  t0=$(date +%s.%N)
  "$bin" "$path" --method "$method" -o "$out" --quiet > "$tmp/log"
  t1=$(date +%s.%N)
  local speed
  speed=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['hand_speed'])" "$out")
  echo "$(echo "$t1 - $t0" | bc) $speed"
}
median() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
printf "%-9s %12s %12s %8s  %s\n" method "old s" "new s" ratio "speeds (old / new m/s)"
for m in proposed previous ra0 optimal; do
  : > "$tmp/old" ; : > "$tmp/new"
  for _ in $(seq "$runs"); do
    read -r t so < <(timed "$old" "$m" "$tmp/old.json"); echo "$t" >> "$tmp/old"
    read -r t sn < <(timed "$new" "$m" "$tmp/new.json"); echo "$t" >> "$tmp/new"
  done
  mo=$(median < "$tmp/old"); mn=$(median < "$tmp/new")
  printf "%-9s %12.3f %12.3f %8.3f  %s / %s\n" "$m" "$mo" "$mn" "$(echo "$mn / $mo" | bc -l)" "$so" "$sn"
done
echo "($runs runs each, interleaved, on $path; old = $rev, new = $(git rev-parse --short HEAD)$(git diff --quiet || echo ' + uncommitted changes'))"
