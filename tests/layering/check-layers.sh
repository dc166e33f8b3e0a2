#!/usr/bin/env bash
# The layering check (docs/architecture.md): dependencies point down only.
# Every #include "tissueq/..." in a library's sources must name a module of a
# lower layer, or the file's own module. Peers of one layer may not include
# each other (the CAN backend knows nothing of the sim backend). tests/,
# examples/ and apps/ use whatever they need (apps sit on top).
#
#   layer 0  rt
#   layer 1  hal (interfaces), learning, firmware_if, kinematics
#   layer 2  sim
#   layer 3  hal_sim, hal_can, hal_video, vision
#   layer 4  control
#   layer 5  system
#   layer 6  apps
#
# Usage: check-layers.sh [SOURCE_ROOT]. Prints one line per violation
# (file:line: module includes module) and exits 1 if there is any.
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/../.." && pwd)}
cd "$root"

rank() {
  case $1 in
    rt) echo 0 ;;
    hal | learning | firmware_if | kinematics) echo 1 ;;
    sim) echo 2 ;;
    hal_sim | hal_can | hal_video | vision) echo 3 ;;
    control) echo 4 ;;
    system) echo 5 ;;
    apps) echo 6 ;;
    *) echo 99 ;;
  esac
}

# The module a source file belongs to, from its path.
module_of_file() {
  case $1 in
    rt/*) echo rt ;;
    hal/sim/*) echo hal_sim ;;
    hal/can/*) echo hal_can ;;
    hal/video/*) echo hal_video ;;
    hal/*) echo hal ;;
    learning/*) echo learning ;;
    kinematics/*) echo kinematics ;;
    firmware_if/*) echo firmware_if ;;
    sim/*) echo sim ;;
    vision/*) echo vision ;;
    control/*) echo control ;;
    system/*) echo system ;;
    apps/*) echo apps ;;
    *) echo "" ;;
  esac
}

# The module an include path names.
module_of_include() {
  case $1 in
    tissueq/rt/*) echo rt ;;
    tissueq/hal/video/*) echo hal_video ;;
    tissueq/hal/*) echo hal ;;
    tissueq/hal_sim/*) echo hal_sim ;;
    tissueq/hal_can/*) echo hal_can ;;
    tissueq/learning/*) echo learning ;;
    tissueq/kinematics/*) echo kinematics ;;
    tissueq/firmware_if/*) echo firmware_if ;;
    tissueq/sim/*) echo sim ;;
    tissueq/vision/*) echo vision ;;
    tissueq/control/*) echo control ;;
    tissueq/system/*) echo system ;;
    tissueq/apps/*) echo apps ;;
    *) echo unknown ;;
  esac
}

bad=0
checked=0
while IFS= read -r file; do
  from=$(module_of_file "$file")
  [ -n "$from" ] || continue
  [ "$from" = apps ] && continue
  from_rank=$(rank "$from")
  while IFS=: read -r line inc; do
    checked=$((checked + 1))
    to=$(module_of_include "$inc")
    [ "$to" = "$from" ] && continue
    to_rank=$(rank "$to")
    if [ "$to" = unknown ] || [ "$to_rank" -ge "$from_rank" ]; then
      echo "$file:$line: $from (layer $from_rank) includes $inc ($to, layer $to_rank)"
      bad=$((bad + 1))
    fi
  done < <(grep -n -o -E '^[[:space:]]*#[[:space:]]*include[[:space:]]+"tissueq/[^"]+"' "$file" |
           sed -E 's/^([0-9]+):.*"(tissueq\/[^"]+)"/\1:\2/')
done < <(find rt hal learning kinematics firmware_if sim vision control system -type f \
           \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' \) 2>/dev/null | sort)

if [ "$bad" -ne 0 ]; then
  echo "layering: $bad include(s) point up or sideways (docs/architecture.md, 'Layers')" >&2
  exit 1
fi
echo "layering: $checked tissueq includes checked, all point down"
