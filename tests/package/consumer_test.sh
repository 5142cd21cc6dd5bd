#!/usr/bin/env bash
# Installs the build tree into a scratch prefix and builds tests/package/consumer against it with
# find_package(imubench). Usage: consumer_test.sh BUILD_DIR SRC_DIR
set -euo pipefail
build="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
[ -f "$tmp/prefix/lib/cmake/imubench/imubenchConfig.cmake" ] || { echo "FAIL: no imubenchConfig.cmake installed"; exit 1; }
[ -f "$tmp/prefix/include/imubench/algorithms/registry.hpp" ] || { echo "FAIL: headers not installed"; exit 1; }
cmake -S "$src/tests/package/consumer" -B "$tmp/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$tmp/prefix" > "$tmp/configure.log" \
  || { cat "$tmp/configure.log"; exit 1; }
cmake --build "$tmp/build" > "$tmp/build.log" || { cat "$tmp/build.log"; exit 1; }
"$tmp/build/consumer"
echo "package_consumer: find_package(imubench) project built and ran"
