#!/usr/bin/env bash
# Byte-for-byte regression of everything the tool writes, for changes that must not change
# behaviour (a restructuring):
#   bash scripts/regress.sh save    run everything into target/regress/baseline
#   bash scripts/regress.sh check   run everything into target/regress/now and compare
# "Everything": plan for every method (and proposed with automatic sections) on every shipped
# path, --table2, --bound, --sets, sim (fig8 and fig6) and validate (proposed and optimal) on the default
# path. Calculation times in table2.md/.csv are the only fields masked (they are measured).
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-}"
case "$mode" in
  save) out=target/regress/baseline ;;
  check) out=target/regress/now ;;
  *) echo "usage: bash scripts/regress.sh save|check" >&2; exit 2 ;;
esac
bash scripts/setup.sh
cargo build --release --quiet --bins
bin=target/release
rm -rf "$out"
mkdir -p "$out"
for p in paths/*.json; do
  # a path made for another arm (its "model" field) is not planned by these methods yet
  if grep -q '"model"' "$p" && ! grep -q '"model": *"models/arm3.xml"' "$p"; then
    echo "skipped $p: made for another arm" >&2
    continue
  fi
  name=$(basename "$p" .json)
  for m in proposed previous ra0 optimal; do
    "$bin/plan" "$p" --method "$m" -o "$out/$name-$m.json" --quiet > /dev/null
  done
  "$bin/plan" "$p" --method proposed --sections auto -o "$out/$name-auto.json" --quiet > /dev/null
  "$bin/plan" "$p" --bound -o "$out/bound-$name/plan.json" > /dev/null
done
"$bin/plan" --method optimal --sets -o "$out/sets/plan.json" --quiet > /dev/null
"$bin/plan" --table2 -o "$out/table2/plan.json" --quiet > /dev/null
# the measured calculation times are the only fields that may differ
sed -i -E 's/^(\| [a-z0-9]+ \| [0-9.]+ \| )[0-9.]+ /\1T /' "$out/table2/table2.md"
sed -i -E 's/^([a-z0-9]+,[0-9.]+,)[0-9.]+,/\1T,/' "$out/table2/table2.csv"
"$bin/sim" "$out/frame-proposed.json" --out "$out/sim-fig8" > /dev/null || true
"$bin/sim" --scenario fig6 --out "$out/sim-fig6" > /dev/null || true
for m in proposed optimal; do
  "$bin/validate" --method "$m" -o "$out/validated-$m.json" > /dev/null 2>&1
done
echo "written: $out ($(find "$out" -type f | wc -l) files)"
if [ "$mode" = check ]; then
  diff -r target/regress/baseline "$out" && echo "byte-identical to target/regress/baseline"
fi
