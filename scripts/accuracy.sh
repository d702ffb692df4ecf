#!/usr/bin/env bash
# Reproduces docs/accuracy.md: builds the accuracy benchmark, runs the full sweep, draws the
# plots and puts the results between the markers of docs/accuracy.md.
#   scripts/accuracy.sh            full sweep (about 20 s of CPU on the documented machine)
#   scripts/accuracy.sh --smoke    the CI subset, results not written to docs/
set -euo pipefail
cd "$(dirname "$0")/.."
smoke=""
[[ "${1:-}" == "--smoke" ]] && smoke="--smoke"
cmake --preset host-release >/dev/null
cmake --build --preset host-release --target accuracy_bench -j 2
out=build/accuracy
mkdir -p "$out"
status=0
build/host-release/tests/accuracy/accuracy_bench $smoke --out "$out" --doc "$out/results.md" >/dev/null || status=$?
if [[ -n "$smoke" ]]; then
  cat "$out/results.md"
  exit "$status"
fi
if ! command -v gnuplot >/dev/null; then
  echo "accuracy.sh: gnuplot is not installed (apt-get install gnuplot-nox); plots not drawn" >&2
  exit 1
fi
gnuplot -e "dat='$out'; out='docs'" tests/accuracy/plots.gp
python3 - "$out/results.md" docs/accuracy.md <<'PY'
import sys
res = open(sys.argv[1], encoding="utf-8").read()
doc = open(sys.argv[2], encoding="utf-8").read()
a, b = "<!-- results: scripts/accuracy.sh -->", "<!-- /results -->"
i, j = doc.index(a) + len(a), doc.index(b)
open(sys.argv[2], "w", encoding="utf-8").write(doc[:i] + "\n" + res + doc[j:])
PY
echo "docs/accuracy.md, docs/accuracy_speed.svg, docs/accuracy_step.svg updated (benchmark exit status $status)"
exit "$status"
