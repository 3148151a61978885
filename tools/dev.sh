#!/usr/bin/env bash
# One entry point for the Quick start:
#   tools/dev.sh app   [scstudio args...]  install what is missing, build, start the GUI
#   tools/dev.sh test  [ctest args...]     install what is missing, build, run the whole test suite
#   tools/dev.sh bench [benchmark args...] build in Release and run the benchmarks
#   tools/dev.sh sanitize                  build with ASan+UBSan and run the test suite
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mode=${1:-app}
shift || true
jobs=${SCS_JOBS:-$(nproc)}

bash "$here/tools/setup-debian.sh"

build() {  # build DIR [cmake args...]
  local dir=$1
  shift
  cmake -S "$here" -B "$dir" -G Ninja "$@" >/dev/null
  cmake --build "$dir" -j "$jobs"
}

case "$mode" in
  app)
    build "$here/build"
    exec "$here/build/app/scstudio" "$@"
    ;;
  test)
    build "$here/build"
    cd "$here/build"
    exec ctest --output-on-failure -j "$jobs" "$@"
    ;;
  bench)
    build "$here/build-release" -DCMAKE_BUILD_TYPE=Release -DSCS_BUILD_GUI=OFF
    exec "$here/build-release/tests/scstudio_bench" "$@"
    ;;
  sanitize)
    # -O1 as sanitizer CI usually builds (a Debug -O0 child ran past the harness's limits),
    # and the harness's child timeouts stretched by one factor for the slower binaries.
    build "$here/build-asan" -DCMAKE_BUILD_TYPE=Debug -DSCS_ASAN=ON -DSCS_UBSAN=ON \
      "-DCMAKE_CXX_FLAGS=-O1 -fno-omit-frame-pointer" "-DCMAKE_C_FLAGS=-O1 -fno-omit-frame-pointer"
    cd "$here/build-asan"
    export SCS_TEST_TIMEOUT_SCALE=${SCS_TEST_TIMEOUT_SCALE:-4}
    export LSAN_OPTIONS="suppressions=$here/tools/lsan.supp:print_suppressions=0"
    # Libraries stay loaded until exit so LeakSanitizer sees what they hold (see the file);
    # preloaded ahead of the ASan runtime, so ASan's link-order check is off.
    cc -shared -fPIC -O2 -o "$here/build-asan/keep_libraries_loaded.so" \
      "$here/tools/keep_libraries_loaded.c"
    export LD_PRELOAD="$here/build-asan/keep_libraries_loaded.so${LD_PRELOAD:+:$LD_PRELOAD}"
    export ASAN_OPTIONS="verify_asan_link_order=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
    export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
    exec ctest --output-on-failure -j "$jobs" "$@"
    ;;
  *)
    echo "usage: tools/dev.sh app|test|bench|sanitize [args...]" >&2
    exit 2
    ;;
esac
