#!/usr/bin/env bash
# The optimal method against the torque margin, on every shipped path: margin 0 to 0.20 in
# steps of 0.01, the speed at N bins and at 2N bins (plan --convergence), then two verdicts:
#   monotone   the speed at N bins never rises with the margin by more than the planner's speed
#              resolution (0.001 m/s): a tighter limit cannot allow a faster motion
#   converged  the N- and 2N-bin speeds agree within 0.5 % at every margin
#   bash scripts/sweep.sh [BINS]      (default 64; about 25 minutes on 2 cores)
# Prints a markdown table per path and the verdicts; exit 1 when a verdict fails.
set -euo pipefail
cd "$(dirname "$0")/.."
bins="${1:-64}"
bash scripts/setup.sh
cargo build --release --quiet --bin plan
bin=$(mktemp -d)
trap 'rm -rf "$bin"' EXIT
cp target/release/plan "$bin/plan"
status=0
for p in paths/*.json; do
  # a path made for another arm (its "model" field) is not planned by these methods yet
  if grep -q '"model"' "$p" && ! grep -q '"model": *"models/arm3.xml"' "$p"; then
    echo "skipped $p: made for another arm" >&2
    continue
  fi
  name=$(basename "$p" .json)
  echo "## $name ($bins and $((2 * bins)) bins)"
  echo
  echo "| margin | speed, $bins bins [m/s] | speed, $((2 * bins)) bins [m/s] | change [%] |"
  echo "|---|---|---|---|"
  prev=""
  mono=ok
  conv=ok
  for i in $(seq 0 20); do
    m=$(printf "0.%02d" "$i")
    line=$("$bin/plan" "$p" --method optimal --margin "$m" --bins "$bins" --convergence \
      -o "$bin/plan.json" --quiet 2>&1 | grep '^convergence:' || true)
    if [ -z "$line" ]; then
      echo "| $m | no plan | no plan | |"
      mono="FAIL: no plan at margin $m"
      continue
    fi
    # convergence: A m/s at N bins, B m/s at 2N bins (T s); change ...
    a=$(echo "$line" | awk '{print $2}')
    b=$(echo "$line" | awk '{print $7}')
    pct=$(awk -v a="$a" -v b="$b" 'BEGIN { printf "%+.2f", 100 * (b - a) / a }')
    echo "| $m | $a | $b | $pct |"
    if [ -n "$prev" ] && awk -v a="$a" -v p="$prev" 'BEGIN { exit !(a > p + 0.001 + 1e-9) }'; then
      [ "$mono" = ok ] && mono="FAIL at margin $m ($a after $prev)"
    fi
    if awk -v x="$pct" 'BEGIN { exit !(x > 0.5 || x < -0.5) }'; then
      [ "$conv" = ok ] && conv="FAIL at margin $m ($pct %)"
    fi
    prev="$a"
  done
  echo
  echo "$name: monotone in the margin: $mono; $bins vs $((2 * bins)) bins within 0.5 %: $conv"
  echo
  if [ "$mono" != ok ] || [ "$conv" != ok ]; then status=1; fi
done
exit $status
