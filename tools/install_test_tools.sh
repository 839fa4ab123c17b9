#!/usr/bin/env bash
# Install the Debian tools the tests use beside the venv: chromium (headless, for the
# report page test) and Xvfb (a virtual display, for the PyBullet window of --gui).
# Idempotent and quiet: a second run only checks.
set -euo pipefail

missing=()
[[ -x /usr/bin/chromium ]] || missing+=(chromium)
[[ -x /usr/bin/xvfb-run ]] || missing+=(xvfb xauth)
if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi
if [[ $(id -u) -ne 0 ]]; then
  SUDO=sudo
else
  SUDO=
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq >/dev/null
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
for tool in /usr/bin/chromium /usr/bin/xvfb-run; do
  [[ -x $tool ]] || { echo "install_test_tools: $tool still missing" >&2; exit 1; }
done
echo "install_test_tools: installed ${missing[*]}"
