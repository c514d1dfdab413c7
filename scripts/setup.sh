#!/usr/bin/env bash
# Idempotent set-up for nacbot: Debian packages for CPU rendering (and the browser
# for tests), a virtualenv in .venv with the pinned Python packages. Safe to re-run.
# Usage: scripts/setup.sh [--test]   (--test also installs Chromium + ChromeDriver and the ros extra)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
want_test=0
extras="test"
[ "${1:-}" = "--test" ] && want_test=1 && extras="test,ros,ray"   # tests also cover the optional ROS 2 and Ray extras
[ -n "${NACBOT_EXTRAS:-}" ] && extras="$extras,$NACBOT_EXTRAS"  # e.g. NACBOT_EXTRAS=ros for --bus ros2

SUDO=""
if [ "$(id -u)" != 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; fi
fi

need_apt=()
# SAPIEN renders on the CPU only with Mesa >= 24 (lavapipe); Debian 12 ships 22.
mesa_ok() {
  local v
  v=$(dpkg-query -W -f='${Version}' mesa-vulkan-drivers 2>/dev/null || true)
  [ -n "$v" ] && dpkg --compare-versions "$v" ge 24 && dpkg -s libvulkan1 >/dev/null 2>&1
}
mesa_ok || need_apt+=(mesa)
if [ "$want_test" = 1 ]; then
  { [ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ]; } || need_apt+=(chromium)
fi

if [ "${#need_apt[@]}" -gt 0 ]; then
  echo "nacbot setup: installing Debian packages (${need_apt[*]}: Mesa Vulkan lavapipe from bookworm-backports for CPU rendering$([ "$want_test" = 1 ] && echo ', Chromium for browser tests'))"
  if [ -r /etc/os-release ] && grep -q 'VERSION_CODENAME=bookworm' /etc/os-release; then
    list=/etc/apt/sources.list.d/nacbot-backports.list
    if ! grep -rqs 'bookworm-backports' /etc/apt/sources.list /etc/apt/sources.list.d/; then
      echo "deb http://deb.debian.org/debian bookworm-backports main" | $SUDO tee "$list" >/dev/null
    fi
    backports=(-t bookworm-backports)
  else
    backports=()
  fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  for p in "${need_apt[@]}"; do
    case "$p" in
      mesa) $SUDO apt-get install -y -qq "${backports[@]}" mesa-vulkan-drivers libvulkan1 >/dev/null ;;
      chromium) $SUDO apt-get install -y -qq chromium chromium-driver >/dev/null ;;
    esac
  done
fi

# Python packages: re-installed only when pyproject.toml changes.
stamp=.venv/.nacbot-installed
hash="$(sha256sum pyproject.toml | cut -d' ' -f1)-$extras"
if [ ! -x .venv/bin/python ] || [ "$(cat "$stamp" 2>/dev/null)" != "$hash" ]; then
  echo "nacbot setup: installing pinned Python packages into .venv (torch, SAPIEN, gradio, FAISS, ...; first run takes several minutes)"
  [ -x .venv/bin/python ] || python3.11 -m venv .venv 2>/dev/null || python3 -m venv .venv
  .venv/bin/python -m pip install -q --upgrade "pip>=24" >/dev/null
  .venv/bin/python -m pip install -q -e ".[$extras]"
  echo "$hash" > "$stamp"
fi
