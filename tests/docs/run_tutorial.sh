#!/usr/bin/env bash
# Runs every ```sh block of a markdown tutorial, in order, as one bash script (set -euo pipefail)
# in a fresh copy of the repository, so that the tutorial runs as written and cannot go stale.
# usage: run_tutorial.sh REPO_ROOT DOC.md
set -euo pipefail
repo=$(cd "$1" && pwd)
doc="$repo/$2"
[ -f "$doc" ] || { echo "run_tutorial.sh: no such tutorial: $doc" >&2; exit 2; }
work=$(mktemp -d "${TMPDIR:-/tmp}/rwtacho-tutorial.XXXXXX")
trap 'rm -rf "$work"' EXIT
# a copy of the sources as a new user would have them (tracked files when this is a git
# checkout, else everything but build outputs)
if git -C "$repo" rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  (cd "$repo" && git ls-files -z --cached --others --exclude-standard) |
    (cd "$repo" && xargs -0 cp --parents -t "$work")
else
  (cd "$repo" && tar --exclude=./build --exclude=./out -cf - .) | (cd "$work" && tar -xf -)
fi
script="$work/.tutorial.sh"
{
  echo "set -euo pipefail"
  awk '/^```sh[[:space:]]*$/ {inblock=1; next} /^```/ {if (inblock) {inblock=0; print ""}; next} inblock {print}' "$doc"
} > "$script"
if [ "$(grep -cv '^\s*$' "$script")" -le 1 ]; then
  echo "run_tutorial.sh: $2 has no sh blocks" >&2
  exit 2
fi
cd "$work"
bash "$script"
