#!/usr/bin/env bash
# Runs the addon test in Debian's Blender, headless, with HOME and caches in a temporary folder so
# that nothing of the user's Blender set-up is read or changed.
# usage: run_addon_test.sh AGMAP_BINARY SHARED_DATA_DIR
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
agmap="$1"
data="$2"
if ! command -v blender >/dev/null; then
  echo "blender is not installed: scripts/install-deps installs Debian's blender" >&2
  exit 1
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export HOME="$work/home" XDG_CONFIG_HOME="$work/config" XDG_CACHE_HOME="$work/cache"
mkdir -p "$HOME"
zip="$("$here/../../scripts/build-blender-extension" "$work")"
blender -b --factory-startup -noaudio --python-exit-code 1 \
  --python "$here/addon_test.py" -- "$agmap" "$zip" "$data" "$work"
