#!/usr/bin/env bash
# Memcheck over a full life cycle of each packaged FMU (the `lifecycle` example: fmi-rs
# and raw C ABI calls, FMU states, refused calls, reset) and over a short master run.
# Fails on any memcheck error (an invalid read or write, a use of uninitialised memory) and
# on any byte definitely lost; prints each run's error and leak summaries.
#
# Needs dist/ (cargo run --release -p fmu-packer -- --out dist) and valgrind.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
suppressions="$root/tests/robustness/valgrind.supp"

cargo build --release --locked -q -p fmu-robustness --example lifecycle
cargo build --release --locked -q -p cosim

logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
status=0

memcheck() {
  local name=$1
  shift
  local log="$logs/$name.log"
  if valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite \
      --suppressions="$suppressions" --log-file="$log" "$@" >"$logs/$name.out" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
  fi
  if grep -qE "Invalid (read|write|free)|uninitialised|Mismatched free" "$log"; then
    result=FAILED
    status=1
  fi
  if ! grep -qE "definitely lost: 0 bytes in 0 blocks|All heap blocks were freed" "$log"; then
    result=FAILED
    status=1
  fi
  echo "valgrind $name: $result"
  grep -E "ERROR SUMMARY|definitely lost:|indirectly lost:|possibly lost:|All heap blocks" "$log" \
    | sed 's/^==[0-9]*== */    /'
  if [ "$result" != ok ]; then
    cat "$logs/$name.out"
    cat "$log"
  fi
}

memcheck lifecycle target/release/examples/lifecycle
memcheck cosim-run target/release/cosim run --scenario fixed-rigid --stop 0.01 \
  --out "$logs/fixed-rigid.csv" --quiet
exit $status
