#!/usr/bin/env bash
# Renders a results folder's report.html to a PNG in headless Chromium, so a reviewer can look
# at the page without opening it (Debian's chromium, installed when missing). The PNG goes
# beside the folder (DIR.png), not into it: a results folder holds only what a run writes.
#   bash scripts/screenshot.sh DIR [OUT.png] [WIDTH]   (width 1200 px; the height fits the page)
set -euo pipefail
dir="${1:?usage: bash scripts/screenshot.sh DIR [OUT.png] [WIDTH]}"
dir="${dir%/}"
out="${2:-$dir.png}"
width="${3:-1200}"
page="$(cd "$dir" && pwd)/report.html"
[ -f "$page" ] || { echo "screenshot: no report.html in $dir" >&2; exit 2; }
if ! command -v chromium >/dev/null; then
  echo "screenshot: installing chromium" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  if ! $sudo apt-get install -y --no-install-recommends chromium >&2; then
    $sudo apt-get update >&2
    $sudo apt-get install -y --no-install-recommends chromium >&2
  fi
fi
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
# the closed network: no background connections, no updates, no first-run pages
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
  --disable-background-networking --disable-component-update --disable-sync
  --hide-scrollbars --user-data-dir="$profile")
# the page's height at this width: a copy of the page whose one added script writes
# document height into the title, read back from the DOM Chromium dumps
probe="$profile/probe.html"
sed 's|</body>|<script>document.title = "height=" + document.documentElement.scrollHeight;</script></body>|' \
  "$page" >"$probe"
height=$(chromium "${flags[@]}" --window-size="$width,800" --dump-dom "file://$probe" 2>/dev/null |
  sed -n 's|.*<title>height=\([0-9]*\)</title>.*|\1|p' | head -1)
[ -n "$height" ] || height=4000
rm -f "$out"
chromium "${flags[@]}" --window-size="$width,$height" --screenshot="$out" "file://$page" \
  >/dev/null 2>&1
[ -s "$out" ] || { echo "screenshot: chromium wrote no $out" >&2; exit 1; }
echo "$out (${width}x$height px)"
