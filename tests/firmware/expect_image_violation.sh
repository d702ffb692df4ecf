#!/usr/bin/env bash
# Negative test of a flight-rule check on the firmware image: builds a firmware image with one
# violation linked in (tests/firmware/CMakeLists.txt) and requires the check to catch it.
#   expect_image_violation.sh symbols BUILD_DIR TARGET ELF PYTHON CHECK_SYMBOLS NM REGEX
#       the image builds; check_symbols.py --image must FAIL with a line matching REGEX
#   expect_image_violation.sh link BUILD_DIR TARGET REGEX
#       the image must NOT link, with an error matching REGEX (the wrapped allocators)
set -uo pipefail
mode=$1 build=$2 target=$3
log=$build/tests/firmware/$target.log
if [ "$mode" = link ]; then
  regex=$4
  if cmake --build "$build" --target "$target" > "$log" 2>&1; then
    echo "FAIL: $target linked although it allocates (the allocators are wrapped with no wrapper defined)"
    exit 1
  fi
  if ! grep -Eq "$regex" "$log"; then
    tail -20 "$log"
    echo "FAIL: $target did not build, but not for the expected reason /$regex/"
    exit 1
  fi
  echo "caught: $target by the wrapped link: $(grep -Eom1 "$regex.*" "$log")"
  exit 0
fi
elf=$4 python=$5 checker=$6 nm=$7 regex=$8
if ! cmake --build "$build" --target "$target" > "$log" 2>&1; then
  tail -20 "$log"
  echo "FAIL: the violation image $target does not build: the negative test tests nothing"
  exit 1
fi
if "$python" "$checker" --image --nm "$nm" "$elf" > "$log.check" 2>&1; then
  cat "$log.check"
  echo "FAIL: check_symbols --image passed $target, which holds a violation"
  exit 1
fi
if ! grep -Eq "$regex" "$log.check"; then
  cat "$log.check"
  echo "FAIL: check_symbols --image rejected $target, but not with /$regex/"
  exit 1
fi
echo "caught: $target by check_symbols --image: $(grep -Em1 "$regex" "$log.check")"
