#!/usr/bin/env bash
# Installs everything Marionette needs from Debian 12 packages. Idempotent: packages already
# present are skipped; runs apt-get as root, or through sudo otherwise.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git ca-certificates
  libglm-dev nlohmann-json3-dev libtinygltf-dev doctest-dev libstb-dev libpng-dev zlib1g-dev
  libassimp-dev
  libglfw3-dev libimgui-dev libgl-dev libegl-dev libosmesa6-dev libegl-mesa0 libgl1-mesa-dri
  xvfb xauth
  clang libclang-rt-14-dev
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
updated=0
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
else
  if [ -n "$SUDO" ] && ! command -v sudo >/dev/null; then
    echo "setup: need root or sudo to install: ${missing[*]}" >&2
    exit 1
  fi
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  updated=1
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Optional test tool: the Khronos glTF validator from the npm registry (Node.js and npm from
# Debian). Best effort: without it, the validator test reports a skip.
if ! command -v npm >/dev/null 2>&1; then
  if [ -z "$SUDO" ] || command -v sudo >/dev/null; then
    [ "$updated" = 1 ] || $SUDO apt-get update -qq || true
    $SUDO apt-get install -y -qq --no-install-recommends nodejs npm >/dev/null 2>&1 ||
      echo "setup: nodejs/npm not installed; the glTF validator test will skip"
  fi
fi
if command -v npm >/dev/null 2>&1 && [ ! -d "$(npm root -g 2>/dev/null)/gltf-validator" ]; then
  $SUDO npm install -g --no-fund --no-audit gltf-validator >/dev/null 2>&1 ||
    echo "setup: could not install gltf-validator; its test will skip"
fi
echo "setup: done"
