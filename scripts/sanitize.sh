#!/usr/bin/env bash
# Builds OpenKRASH with clang under AddressSanitizer and
# UndefinedBehaviorSanitizer (plus libFuzzer's coverage instrumentation, so
# the same build serves scripts/fuzz.sh) in build-san/, and runs the whole
# test suite in it. Any undefined behaviour or memory error fails its test.
# Used by .ci/run after scripts/test.sh.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/scripts/setup.sh"
# clang 14 and its sanitizer/libFuzzer runtimes: only this stage needs them.
if ! command -v clang++-14 >/dev/null 2>&1; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends clang-14 libclang-rt-14-dev >/dev/null
fi
BUILD="${OPENKRASH_SAN_BUILD_DIR:-$ROOT/build-san}"
LAUNCHER=""
command -v ccache >/dev/null 2>&1 && LAUNCHER="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  # -O1 and line tables: readable reports at a third of a -O0 build's run time.
  CC=clang-14 CXX=clang++-14 cmake -S "$ROOT" -B "$BUILD" -G Ninja $LAUNCHER \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
    -DOPENKRASH_SANITIZE=ON -DOPENKRASH_FUZZ=ON -DOPENKRASH_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$BUILD" -j "$(nproc)"
if [ "${1:-}" = "--build-only" ]; then exit 0; fi
cd "$BUILD"
# Leaks are checked too (LSan), except in the system libraries (fuzz/lsan.supp).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$ROOT/fuzz/lsan.supp"
ctest --output-on-failure -j "$(nproc)" --timeout 1800
