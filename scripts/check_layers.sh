#!/usr/bin/env bash
# Checks the include layering of core/ (core/README.md): a folder may include only itself and
# folders below it in LAYERS, so no include points up and no include cycle between folders can
# exist; the model implementations are reached only through core/model(s). Also: core/ includes no GL, GLFW or ImGui; render/ includes no ImGui.
# Usage: scripts/check_layers.sh [ROOT]   (exit 1 and one line per violation on failure)
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
LAYERS=(util math skeleton motion format rig plan text body io model synth mocap models compose edit metrics timeline)
# Motion model implementations: only the model registry (core/models) may name them.
declare -A IMPLS=([synth]=1 [mocap]=1)
declare -A rank
for i in "${!LAYERS[@]}"; do rank[${LAYERS[$i]}]=$i; done
bad=0
for dir in "$root"/core/*/; do
  own=$(basename "$dir")
  if [ -z "${rank[$own]+x}" ]; then
    echo "core/$own: folder not in the layer list (add it to LAYERS and core/README.md)"; bad=1; continue
  fi
  while IFS=: read -r file line inc; do
    dep=$(sed -E 's|.*"core/([a-z_]+)/.*|\1|' <<<"$inc")
    if [ -z "${rank[$dep]+x}" ]; then
      echo "${file#$root/}:$line: includes unknown folder core/$dep"; bad=1
    elif [ "${rank[$dep]}" -gt "${rank[$own]}" ]; then
      echo "${file#$root/}:$line: core/$own includes core/$dep, a higher layer"; bad=1
    elif [ -n "${IMPLS[$dep]+x}" ] && [ "$dep" != "$own" ] && [ "$own" != models ]; then
      echo "${file#$root/}:$line: core/$own reaches into the motion model core/$dep (use core/model, core/models)"; bad=1
    fi
  done < <(grep -nHE '^\s*#\s*include\s+"core/' "$dir"*.h "$dir"*.cpp 2>/dev/null || true)
done
if grep -rnHE '^\s*#\s*include\s+[<"](GL/|GLFW/|EGL/|imgui|glad)' "$root"/core; then
  echo "core/ must not include GL, GLFW, EGL or ImGui headers"; bad=1
fi
if grep -rnHE '^\s*#\s*include\s+[<"]imgui' "$root"/render; then
  echo "render/ must not include ImGui"; bad=1
fi
[ $bad -eq 0 ] && echo "layers: ok (${#LAYERS[@]} core folders, no upward include)"
exit $bad
