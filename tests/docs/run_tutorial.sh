#!/usr/bin/env bash
# Runs every ```sh block of a markdown tutorial, in order, as one bash script (set -euo pipefail)
# in a fresh copy of the repository, so that the tutorial runs as written and cannot go stale.
# usage: run_tutorial.sh REPO_ROOT DOC.md [DOC.md ...]
# Several tutorials share one copy and its build directory (a fresh build of the tool costs
# minutes of CI, an incremental one seconds): before each tutorial after the first, the sources
# are reset to a snapshot taken at the start (files the last tutorial changed are copied back,
# files it added are removed; build/ stays), so each tutorial runs as it would on its own, and
# a change to the repository during the run does not leak in. Each tutorial's time is printed.
set -euo pipefail
repo=$(cd "$1" && pwd)
shift
[ $# -ge 1 ] || { echo "usage: run_tutorial.sh REPO_ROOT DOC.md [DOC.md ...]" >&2; exit 2; }
for d in "$@"; do
  [ -f "$repo/$d" ] || { echo "run_tutorial.sh: no such tutorial: $repo/$d" >&2; exit 2; }
done
# the copy's parent: RWTACHO_TUTORIAL_PARENT (the ctest sets it to its build tree, where a ccache
# launcher of that build with base_dir = the repository finds the same relative paths), else TMPDIR
parent=${RWTACHO_TUTORIAL_PARENT:-${TMPDIR:-/tmp}}
mkdir -p "$parent"
work=$(mktemp -d "$parent/rwtacho-tutorial.XXXXXX")
list="$work.files"
pristine="$work.snapshot"
trap 'rm -rf "$work" "$list" "$list.times" "$pristine"' EXIT
# the sources as a new user would have them (tracked files when this is a git checkout, else
# everything but build outputs)
if git -C "$repo" rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  (cd "$repo" && git ls-files -z --cached --others --exclude-standard) > "$list"
else
  (cd "$repo" && find . \( -path ./build -o -path ./out \) -prune -o -type f -print0) > "$list"
fi
mkdir -p "$pristine"
(cd "$repo" && xargs -0 cp --parents -t "$pristine" < "$list")
(cd "$pristine" && xargs -0 cp --parents -t "$work" < "$list")

reset_sources() {
  # remove what the last tutorial added (outside build/), copy back what it changed; unchanged
  # files keep their time stamps, so the next build is incremental
  local keep="$work.keep"
  tr '\0' '\n' < "$list" | sed 's|^\./||' | sort > "$keep"
  (cd "$work" && find . -path ./build -prune -o -type f -print | sed 's|^\./||' | sort) |
    comm -23 - "$keep" | (cd "$work" && xargs -r -d '\n' rm -f)
  rm -f "$keep"
  while IFS= read -r -d '' f; do
    if ! cmp -s "$pristine/$f" "$work/$f"; then
      cp --parents -t "$work" "$f"
    fi
  done < "$list"
}

first=1
for doc in "$@"; do
  if [ "$first" -eq 0 ]; then
    (cd "$pristine" && reset_sources)
  fi
  first=0
  script="$work/.tutorial.sh"
  {
    echo "set -euo pipefail"
    awk '/^```sh[[:space:]]*$/ {inblock=1; next} /^```/ {if (inblock) {inblock=0; print ""}; next} inblock {print}' "$repo/$doc"
  } > "$script"
  if [ "$(grep -cv '^\s*$' "$script")" -le 1 ]; then
    echo "run_tutorial.sh: $doc has no sh blocks" >&2
    exit 2
  fi
  echo "== $doc"
  start=$SECONDS
  (
    cd "$work"
    bash "$script"
    times > "$list.times"  # the children's CPU time is its second line (no subshell may run times)
    echo "== $doc: passed in $((SECONDS - start)) s wall, CPU (user, sys) $(tail -n 1 "$list.times")"
  )
done
