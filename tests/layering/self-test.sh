#!/usr/bin/env bash
# The layering check must fail on a tree with an upward include and pass on
# one without: a check that cannot fail is no check.
set -euo pipefail
check="$(cd "$(dirname "$0")" && pwd)/check-layers.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/rt/include/tissueq/rt" "$tmp/hal/can/src" "$tmp/control/src"
printf '#include "tissueq/rt/status.hpp"\n' >"$tmp/control/src/ok.cpp"
"$check" "$tmp" >/dev/null || { echo "self-test: a clean tree was refused" >&2; exit 1; }
printf '#include "tissueq/control/controller.hpp"\n' >"$tmp/rt/include/tissueq/rt/up.hpp"
if out=$("$check" "$tmp" 2>&1); then echo "self-test: an upward include passed" >&2; exit 1; fi
grep -q 'rt/include/tissueq/rt/up.hpp:1: rt (layer 0) includes tissueq/control/controller.hpp' <<<"$out"
rm "$tmp/rt/include/tissueq/rt/up.hpp"
printf '#include "tissueq/hal_sim/sim_arm.hpp"\n' >"$tmp/hal/can/src/side.cpp"
if "$check" "$tmp" >/dev/null 2>&1; then echo "self-test: a sideways include passed" >&2; exit 1; fi
rm "$tmp/hal/can/src/side.cpp"
# The kinematics layer (1) is below the backends and may not reach the plant (2).
mkdir -p "$tmp/kinematics/src"
printf '#include "tissueq/kinematics/rcm.hpp"\n' >"$tmp/hal/can/src/down.cpp"
"$check" "$tmp" >/dev/null || { echo "self-test: hal_can -> kinematics was refused" >&2; exit 1; }
printf '#include "tissueq/sim/scene.hpp"\n' >"$tmp/kinematics/src/up.cpp"
if "$check" "$tmp" >/dev/null 2>&1; then echo "self-test: kinematics -> sim passed" >&2; exit 1; fi
echo "layering self-test: upward and sideways includes are refused"
