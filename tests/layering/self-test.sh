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
echo "layering self-test: upward and sideways includes are refused"
