# Shared by the host checks tests/vm/host/*.sh (sourced, not run: can-vm.sh runs only *.sh).
# Usage in a check: . "$(dirname "$0")/lib.inc"; check_init NAME "$@"
#   check_init NAME FILES_DIR BUILD_DIR: sets files, build, out (a temporary dir, removed at exit)
#   need FILE: FILE (in files) must exist and be non-empty
#   need_raw FILE: the same for a raw recording the check decodes; a failure prints its path
#     and how to replay the check from it
#   analyze LOG TAG: rwtacho analyze --diagnose LOG; sets verdict and samples, prints them
#   error_before TAG: the error (nats/sample) of the paper's model on the log of analyze TAG
#   final_error TAG: the error (nats/sample) of the model with every effect the analysis named
#   die MESSAGE: fails the check
check_init() {
  name=$1; files=${2:?FILES_DIR}; build=${3:?BUILD_DIR}
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
}
raws=()
die() {
  echo "$name: $*" >&2
  for r in "${raws[@]}"; do
    echo "$name: raw recording kept: $(realpath "$r") (replay: bash $(realpath "$0") $(realpath "$files") $(realpath "$build"))" >&2
  done
  exit 1
}
need() { [[ -s $files/$1 ]] || die "the guest printed no $1"; }
need_raw() { need "$1"; raws+=("$files/$1"); }
analyze() {
  "$build/src/cli/rwtacho" analyze "$1" --diagnose --quiet --json "$out/$2.json" || die "rwtacho analyze failed on $1"
  verdict=$(sed -n 's/.*"verdict": *"\([^"]*\)".*/\1/p' "$out/$2.json" | head -n1)
  samples=$(sed -n 's/.*"samples": *\([0-9]*\).*/\1/p' "$out/$2.json" | head -n1)
  echo "$name: $2: $samples samples; verdict: $verdict"
}
error_before() {
  python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["error_before"])' "$out/$1.json"
}
final_error() {
  python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["final_error"])' "$out/$1.json"
}
