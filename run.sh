#!/usr/bin/env bash
# One entry point that does all set-up on a fresh Debian 12 machine.
#   ./run.sh main   install deps, build, run the main job (see README)
#   ./run.sh test   install deps, build, run the test suite
#   ./run.sh build  install deps and build only
set -euo pipefail
cd "$(dirname "$0")"

BUILD_DIR=${TRACER_BUILD_DIR:-build}
JOBS=${TRACER_JOBS:-$(nproc)}

./install_deps.sh
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"

case "${1:-main}" in
  build) ;;
  test)
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" ;;
  main)
    exec "$BUILD_DIR/bin/tracer" main ;;
  *)
    echo "usage: ./run.sh [main|test|build]" >&2; exit 2 ;;
esac
