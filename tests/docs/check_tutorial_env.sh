#!/usr/bin/env bash
# docs.tutorial_env: what docs.tutorials hands its copy, checked in a second on a one-block
# tutorial in a scratch repository: the copy lives under RWTACHO_TUTORIAL_PARENT (the build tree,
# so that a ccache launcher with base_dir = the repository sees the same relative paths), its
# commands see this build's compiler launcher (empty when the build has none), and the copy is
# gone afterwards.
# usage: check_tutorial_env.sh RUN_TUTORIAL_SH EXPECTED_PARENT [EXPECTED_LAUNCHER_ELEMENT...]
# (the launcher as CMake's list, one argument per element)
set -euo pipefail
run=$1 parent=$2
shift 2
launcher=$(IFS=';' && echo "$*")
scratch=$(mktemp -d "${TMPDIR:-/tmp}/rwtacho-tutorial-env.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$scratch/repo" "$scratch/result"
# shellcheck disable=SC2016 # the block is the tutorial's, expanded when it runs
printf '%s\n' '```sh' 'pwd > "$RESULT_DIR/pwd"' \
  'printf "%s" "${CMAKE_CXX_COMPILER_LAUNCHER-}" > "$RESULT_DIR/launcher"' '```' > "$scratch/repo/doc.md"
RESULT_DIR=$scratch/result bash "$run" "$scratch/repo" doc.md > "$scratch/run.log" 2>&1 ||
  { cat "$scratch/run.log"; echo "FAIL: run_tutorial.sh failed" >&2; exit 1; }
copy=$(cat "$scratch/result/pwd")
status=0
case "$copy" in
  "$parent"/rwtacho-tutorial.*) echo "ok: the copy was $copy" ;;
  *) echo "FAIL: the copy was $copy, not under $parent" >&2; status=1 ;;
esac
if [ -e "$copy" ]; then
  echo "FAIL: the copy $copy is still there" >&2; status=1
fi
seen=$(cat "$scratch/result/launcher")
if [ "$seen" = "$launcher" ]; then
  echo "ok: the tutorial's commands see CMAKE_CXX_COMPILER_LAUNCHER='$seen'"
else
  echo "FAIL: the tutorial's commands see CMAKE_CXX_COMPILER_LAUNCHER='$seen', expected '$launcher'" >&2; status=1
fi
exit $status
