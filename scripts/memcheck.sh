#!/usr/bin/env bash
# Runs crates/fmu/tests/memory_cycles.rs (FMU life cycles through the C ABI, each through every
# path: both control modes, both interfaces, the FMU-state calls, reset, the vehicle) under
# valgrind memcheck. Fails on any definitely or indirectly lost byte and on any invalid read
# or write. 200 cycles per model by default (a leak of one cycle shows 200 times; about a
# minute), EWB_CYCLES=1000 for the long run. Installs valgrind with apt-get when it is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
export EWB_CYCLES="${EWB_CYCLES:-200}"
if ! command -v valgrind >/dev/null; then
    apt-get install -y -qq valgrind >/dev/null 2>&1 || { apt-get update -qq && apt-get install -y -qq valgrind; }
fi
cargo build --release --quiet --examples
bin=$(cargo test --release --test memory_cycles --no-run --message-format=json 2>/dev/null \
      | python3 -c 'import json,sys
for l in sys.stdin:
    m = json.loads(l)
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["target"]["name"] == "memory_cycles":
        print(m["executable"])')
log=target/memcheck.log
valgrind --leak-check=full --show-leak-kinds=definite,indirect \
    --errors-for-leak-kinds=definite,indirect --error-exitcode=3 --log-file="$log" \
    "$bin" --ignored --test-threads=1 --nocapture "${@}"
grep -E "ERROR SUMMARY|definitely lost|indirectly lost|in use at exit" "$log" | sed 's/^==[0-9]*== /memcheck: /'
