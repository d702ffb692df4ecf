# Shared by the host checks tests/vm/host/*.sh (sourced, not run: can-vm.sh runs only *.sh).
# Usage in a check: . "$(dirname "$0")/lib.inc"; check_init NAME "$@"
#   check_init NAME FILES_DIR BUILD_DIR: sets files, build, out (a temporary dir, removed at exit)
#   need FILE: FILE (in files) must exist and be non-empty
#   analyze LOG TAG: rwtacho analyze --diagnose LOG; sets verdict and samples, prints them
#   jitter_sigma TAG: the sampling_jitter sigma (s) analyze TAG fitted, or none
#   error_before TAG: the error (nats/sample) of the paper's model on the log of analyze TAG
#   nominal_csv CSV OUT: the count log CSV with its t_nominal column as t (the ticks' instants)
#   die MESSAGE: fails the check
check_init() {
  name=$1; files=${2:?FILES_DIR}; build=${3:?BUILD_DIR}
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
}
die() { echo "$name: $*" >&2; exit 1; }
need() { [[ -s $files/$1 ]] || die "the guest printed no $1"; }
analyze() {
  "$build/src/cli/rwtacho" analyze "$1" --diagnose --quiet --json "$out/$2.json" || die "rwtacho analyze failed on $1"
  verdict=$(sed -n 's/.*"verdict": *"\([^"]*\)".*/\1/p' "$out/$2.json" | head -n1)
  samples=$(sed -n 's/.*"samples": *\([0-9]*\).*/\1/p' "$out/$2.json" | head -n1)
  echo "$name: $2: $samples samples; verdict: $verdict"
}
jitter_sigma() {
  python3 -c 'import json, sys
p = json.load(open(sys.argv[1])).get("final_params", {}).get("sampling_jitter", {}).get("params", {})
print(p.get("sigma", "none"))' "$out/$1.json"
}
nominal_csv() {
  awk -F, 'BEGIN { OFS = "," } /^#/ { print; next }
    /^t,/ { for (i = 1; i <= NF; i++) if ($i == "t_nominal") c = i; print; next } { $1 = $c; print }' "$1" >"$2"
}
error_before() {
  python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["error_before"])' "$out/$1.json"
}
