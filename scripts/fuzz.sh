#!/usr/bin/env bash
# Coverage-guided fuzzing (libFuzzer through cargo-fuzz) of every decoder that takes outside
# bytes in Rust: case JSON, study files, survey CSV. Each target runs a fixed number of
# executions from the seed corpus in fuzz/seeds/<target> (copied, so the repository is not
# changed) and prints its executions and result. Needs a nightly Rust toolchain.
#
#   bash scripts/fuzz.sh [RUNS_PER_TARGET]     (default 200000)
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-200000}"
targets=(case_json study_json survey_csv)

if ! rustup toolchain list 2>/dev/null | grep -q '^nightly'; then
  echo "fuzz: a nightly Rust toolchain is needed (rustup toolchain install nightly)" >&2
  exit 2
fi
if ! command -v cargo-fuzz >/dev/null 2>&1; then
  echo "fuzz: installing cargo-fuzz (coverage-guided fuzzing driver), about 3 minutes"
  cargo install cargo-fuzz
fi

status=0
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for t in "${targets[@]}"; do
  mkdir -p "$work/$t"
  cp fuzz/seeds/"$t"/* "$work/$t"/
  log="$work/$t.log"
  echo "fuzz: $t, $runs executions"
  if cargo +nightly fuzz run --fuzz-dir fuzz "$t" "$work/$t" -- -runs="$runs" -max_len=65536 -print_final_stats=1 >"$log" 2>&1; then
    execs=$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -Eo '[0-9]+$' || echo '?')
    cov=$(grep -Eo 'cov: [0-9]+' "$log" | tail -1 || true)
    echo "fuzz: $t: $execs executions, ${cov:-cov: ?}, no crash"
  else
    status=1
    echo "fuzz: $t: FAILED, the crashing input and stack are below"
    grep -E 'panicked|ERROR|SUMMARY|Test unit written|Base64' "$log" | head -20
  fi
done
exit $status
