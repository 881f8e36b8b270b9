#!/usr/bin/env bash
# Renders a contact sheet for every action in the catalog (and a few seeds) into a folder, to
# look at the whole motion library at once. Usage: scripts/action_sheets.sh [OUT_DIR] [SEEDS...]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/action-sheets}
shift || true
seeds=("${@:-1}")
mkdir -p "$out"
for id in $(./build/marionette generate --list-actions | awk '{print $1}'); do
  for s in "${seeds[@]}"; do
    n=$(./build/marionette generate --action "$id" --seed "$s" -o "$out/$id.json" | sed -n 's/.*(\([0-9]*\) frames.*/\1/p')
    step=$(( (n - 1) / 9 )); [ "$step" -lt 1 ] && step=1
    ./build/marionette render "$out/$id.json" --sheet --frames "0:-1:$step" --cols 10 --size 150x220 \
      -o "$out/${id}_s$s.png" > /dev/null
  done
done
echo "sheets in $out"
