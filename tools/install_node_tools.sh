#!/usr/bin/env bash
# Install the Node libraries Foxglove uses (pinned in test/foxglove/package-lock.json) into
# test/foxglove/node_modules, for the tests that decode recordings as Foxglove does. Skipped
# when node_modules matches the lock already; needs node >= 20 and npm.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
DIR=$ROOT/test/foxglove
say() { printf 'install_node_tools: %s\n' "$*"; }
die() { printf 'install_node_tools: error: %s\n' "$*" >&2; exit 1; }

command -v node >/dev/null || die "node is not installed (apt-get install nodejs npm)"
command -v npm >/dev/null || die "npm is not installed (apt-get install npm)"
major=$(node -p 'process.versions.node.split(".")[0]')
((major >= 20)) || die "node $(node --version) is too old; the Foxglove libraries need >= 20"

stamp=$DIR/node_modules/.rot_lock_hash
lock_hash=$(sha256sum "$DIR/package-lock.json" | cut -d' ' -f1)
if [[ -f $stamp && $(cat "$stamp") == "$lock_hash" ]]; then
  say "ok: $DIR/node_modules is up to date"
  exit 0
fi
say "installing the pinned Foxglove libraries into $DIR/node_modules"
# --ignore-scripts: the decoders need no install script (protobufjs' postinstall only
# checks versions)
(cd "$DIR" && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error) \
  || die "npm ci failed in $DIR"
printf '%s' "$lock_hash" > "$stamp"
say "ok: $DIR/node_modules"
