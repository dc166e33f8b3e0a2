#!/usr/bin/env bash
# Installs the build into a scratch prefix and builds and runs a program that
# finds it with find_package(tissueq). Usage: check-package.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/tissueq-package.XXXXXX")
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/tests/integration/package_consumer" -B "$work/consumer" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/consumer" >/dev/null
# The image/video module is installed beside the libraries; an outside
# program's media() loads it (here named by TISSUEQ_MEDIA_MODULE: the prefix
# is not the one the build was configured for).
module="$work/prefix/lib/tissueq/libtissueq_media.so"
[[ -f $module ]] || { echo "check-package: $module not installed" >&2; exit 1; }
TISSUEQ_MEDIA_MODULE="$module" "$work/consumer/consumer"
