#!/usr/bin/env bash
# Planning time of this checkout against an earlier commit, measured in one run:
#   bash scripts/bench_against.sh REV [RUNS] [PATH]
# builds REV's release `plan` in a worktree under target/bench-against/, then runs both
# binaries interleaved (old, new, old, new, ...) RUNS times (default 5) per method on PATH
# (default paths/frame.json, the Table I arm), and prints each method's median wall time, the
# ratio new / old and each side's planned speed ("differs" when a side's runs disagree).
set -euo pipefail
cd "$(dirname "$0")/.."
given="${1:?usage: bash scripts/bench_against.sh REV [RUNS] [PATH]}"
runs="${2:-5}"
case "$runs" in
  ''|*[!0-9]*|0) echo "bench_against: RUNS must be a positive whole number, got '$runs'" >&2; exit 2 ;;
esac
path="${3:-paths/frame.json}"
root=$(pwd)
# the worktree is keyed by the commit, so a moving name (main, HEAD~1) is never stale
rev=$(git rev-parse --short "$given^{commit}")
work="$root/target/bench-against/$rev"
if [ ! -x "$work/target/release/plan" ]; then
  rm -rf "$work"
  git worktree prune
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
  if ! "$bin" "$path" --method "$method" -o "$out" --quiet > "$tmp/log" 2>&1; then
    echo "bench_against: $bin failed on $path with --method $method:" >&2
    cat "$tmp/log" >&2
    exit 1
  fi
  t1=$(date +%s.%N)
  local speed
  speed=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['hand_speed'])" "$out")
  echo "$(echo "$t1 - $t0" | bc) $speed"
}
# a side's speed, or "differs" when its runs planned different speeds
speed_of() { if [ "$(sort -u "$1" | wc -l)" -eq 1 ]; then head -1 "$1"; else echo differs; fi; }
median() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
printf "%-9s %12s %12s %8s  %s\n" method "old s" "new s" ratio "speeds (old / new m/s)"
for m in proposed previous ra0 optimal; do
  : > "$tmp/old" ; : > "$tmp/new" ; : > "$tmp/old.speeds" ; : > "$tmp/new.speeds"
  for _ in $(seq "$runs"); do
    timed "$old" "$m" "$tmp/old.json" > "$tmp/one"
    read -r t so < "$tmp/one"; echo "$t" >> "$tmp/old"; echo "$so" >> "$tmp/old.speeds"
    timed "$new" "$m" "$tmp/new.json" > "$tmp/one"
    read -r t sn < "$tmp/one"; echo "$t" >> "$tmp/new"; echo "$sn" >> "$tmp/new.speeds"
  done
  mo=$(median < "$tmp/old"); mn=$(median < "$tmp/new")
  printf "%-9s %12.3f %12.3f %8.3f  %s / %s\n" "$m" "$mo" "$mn" "$(echo "$mn / $mo" | bc -l)" \
    "$(speed_of "$tmp/old.speeds")" "$(speed_of "$tmp/new.speeds")"
done
echo "($runs runs each, interleaved, on $path; old = $rev, new = $(git rev-parse --short HEAD)$(git diff --quiet || echo ' + uncommitted changes'))"
