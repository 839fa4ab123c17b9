#!/usr/bin/env bash
# Install Debian's chromium (used headless by the report tests) when /usr/bin/chromium is
# missing. Idempotent and quiet: a second run only checks.
set -euo pipefail

if [[ -x /usr/bin/chromium ]]; then
  exit 0
fi
if [[ $(id -u) -ne 0 ]]; then
  SUDO=sudo
else
  SUDO=
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq >/dev/null
$SUDO apt-get install -y -qq --no-install-recommends chromium >/dev/null
[[ -x /usr/bin/chromium ]] || { echo "install_chromium: /usr/bin/chromium still missing" >&2; exit 1; }
echo "install_chromium: installed $(/usr/bin/chromium --version 2>/dev/null || echo chromium)"
