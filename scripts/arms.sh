#!/usr/bin/env bash
# The shipped arms side by side (README, "Results"): for each arm and its shipped path,
# the speeds of optimal, ra0 and proposed at the defaults with their planning times, and the
# simulated peak of the optimal plan (sim, fig8, the model's servo). Release build; one plan at
# a time (the machine has 2 cores: timings taken side by side would mean nothing).
#   bash scripts/arms.sh            writes results/arms.md, prints it, and puts it in the README
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo build --release --quiet --bins
bin=target/release
out=target/arms
rm -rf "$out"
mkdir -p "$out" results
table="| arm | joints | task (m) | Sigma | path | optimal [m/s] | ra0 [m/s] | proposed [m/s] | optimal over ra0 | planning time optimal / ra0 / proposed [s] | sim of optimal: peak \|tau\|/tau_lim (joint), gate |
|---|---|---|---|---|---|---|---|---|---|---|"
for pair in "models/arm3.xml paths/frame.json" "models/iiwa14.xml paths/iiwa_frame.json" "models/ur5e.xml paths/ur5e_frame.json"; do
  set -- $pair
  model=$1 path=$2 name=$(basename "$model" .xml)
  info=$("$bin/plan" "$path" --model "$model" --info)
  joints=$(grep -c -E '^  [0-9]+ ' <<<"$info" || true)
  task=$(grep -o -E 'task [a-z]+ \(m = [0-9]+\)' <<<"$info" | sed -E 's/task ([a-z]+) \(m = ([0-9]+)\)/\1 (\2)/' || true)
  sigma=$(grep -o -E 'Sigma \[[^]]*\]' <<<"$info" | sed 's/Sigma //' || true)
  [ -n "$task" ] || task="planar (2)"
  [ -n "$sigma" ] || sigma="[1, 1, 1]"
  # a Sigma of one joint alone as Rx = q_i
  sigma=$(awk -v s="$sigma" 'BEGIN { gsub(/[][ ]/, "", s); n = split(s, v, ","); one = 0; for (i = 1; i <= n; i++) { if (v[i] + 0 == 1) { if (one) { one = -1 } else if (!one) { one = i } } else if (v[i] + 0 != 0) { one = -1 } } if (one > 0) { printf "Rx = q%d", one } else { printf "[%s]", s } }')
  declare -A speed secs
  for m in optimal ra0 proposed; do
    line=$("$bin/plan" "$path" --model "$model" --method "$m" -o "$out/$name-$m.json" --quiet | head -1)
    speed[$m]=$(sed -E 's/.*: ([0-9.]+) m\/s.*/\1/' <<<"$line")
    secs[$m]=$(sed -E 's/.*planned in ([0-9.]+) s.*/\1/' <<<"$line")
  done
  sim=$("$bin/sim" "$out/$name-optimal.json" --out "$out/sim-$name" 2>&1 || true)
  peak=$(grep -E '^  joint [0-9]+: peak' <<<"$sim" | sed -E 's/  joint ([0-9]+): peak \|tau\|\/tau_lim ([0-9.]+).*/\2 \1/' | sort -rn | head -1)
  gate=$(grep -q '^PASS' <<<"$sim" && echo pass || echo fail)
  gain=$(awk -v a="${speed[optimal]}" -v b="${speed[ra0]}" 'BEGIN { printf "%+.1f %%", 100 * (a / b - 1) }')
  table+=$'\n'"| $name | $joints | $task | $sigma | $(basename "$path" .json) | ${speed[optimal]} | ${speed[ra0]} | ${speed[proposed]} | $gain | ${secs[optimal]} / ${secs[ra0]} / ${secs[proposed]} | ${peak% *} (joint ${peak#* }), $gate |"
done
echo "$table" > results/arms.md
cat results/arms.md
# the README's results: the table between its markers, with the commit it was measured at
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
block="$table

One run each, release build on this 2-core machine, one plan at a time (\`bash scripts/arms.sh\`
at $commit)."
BLOCK="$block" python3 - README.md <<'PY'
import os, sys
p = sys.argv[1]
s = open(p).read()
begin, end = "<!-- begin scripts/arms.sh -->\n", "\n<!-- end scripts/arms.sh -->"
a, b = s.index(begin) + len(begin), s.index(end)
open(p, "w").write(s[:a] + os.environ["BLOCK"] + s[b:])
PY
echo "README.md: results table updated"
