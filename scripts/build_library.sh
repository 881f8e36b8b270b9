#!/usr/bin/env bash
# Rebuilds assets/mocap/cmu.mdb (the "mocap" model's database) from the CMU motion capture files.
# Usage: scripts/build_library.sh [CMU_DIR] [MARIONETTE_BINARY]
# Held back (not in the database) for a later naturalness comparison against unseen captures:
# about 10 % of the walks and jumps: walks 07_06, 131_11; jumps 16_05, 118_10, 118_20.
# (The only run, 02_03, is too short to spare.)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
data=${1:-$root/../shared/data/cmu}
bin=${2:-$root/build/marionette}
holdout=07_06,131_11,16_05,118_10,118_20
# Labels (assets/mocap/cmu_labels.json, or $LABELS): segments by trial and time; without them
# whole trials are labelled from trials.tsv's descriptions.
labels_file=${LABELS:-$root/assets/mocap/cmu_labels.json}
labels=()
[ -f "$labels_file" ] && labels=(--labels "$labels_file")
"$bin" library build "$data" "${labels[@]}" --exclude "$holdout" --quiet -o "$root/assets/mocap/cmu.mdb"
du -h "$root/assets/mocap/cmu.mdb"
