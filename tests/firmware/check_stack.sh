#!/usr/bin/env bash
# Stack proof of a firmware image: the call graphs (-fcallgraph-info) of everything the image's
# interrupt handlers and task run, its own objects, the board platform's and the flight core's,
# through check_callgraph.py: no recursion, no indirect call, each entry within its budget.
#   check_stack.sh BUILD_DIR IMAGE PYTHON CHECK_CALLGRAPH [--entry REGEX=BYTES | --allow-external NAME]...
# (the Cortex-M runtime's startup.c is C outside the flight profile: its Reset_Handler calls the
# constructors through pointers; it runs before main, on the same stack, and returns nothing to it)
set -euo pipefail
build=$1 image=$2 python=$3 checker=$4
shift 4
mapfile -t graphs < <(find "$build/src/firmware/tacho_demo/CMakeFiles/$image.dir" \
  "$build/src/firmware/tacho_demo/CMakeFiles/rwtacho_demo_common.dir" "$build/platform/mps2_an386" "$build/src/core" \
  -name '*.ci' | sort)
if [ ${#graphs[@]} -lt 10 ]; then
  echo "FAIL: only ${#graphs[@]} call graphs under $build (built with -fcallgraph-info? a compiler cache that" \
       "does not restore .ci files leaves them out: rebuild without it)"
  exit 1
fi
exec "$python" "$checker" "$@" "${graphs[@]}"
