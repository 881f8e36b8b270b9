#!/usr/bin/env bash
# Sets up, builds and runs the main job: the editor when a display is available, otherwise the
# headless demo (a rendered PNG contact sheet and the exported motion).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh release marionette
exec ./build/marionette "$@"
