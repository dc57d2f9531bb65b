#!/usr/bin/env bash
# Installs the Debian packages the build needs when they are missing:
#   libmujoco-dev  MuJoCo 2.2.2 headers and library (bound with bindgen in build.rs)
#   libclang-dev   libclang, which bindgen loads to read the headers
#   python3-venv   the Python package's virtual environment (scripts/python.sh)
set -euo pipefail
need=()
for pkg in libmujoco-dev libclang-dev python3-venv; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || need+=("$pkg")
done
[ ${#need[@]} -eq 0 ] && exit 0
echo "setup: installing ${need[*]}" >&2
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
if ! $sudo apt-get install -y --no-install-recommends "${need[@]}" >&2; then
  $sudo apt-get update >&2
  $sudo apt-get install -y --no-install-recommends "${need[@]}" >&2
fi
