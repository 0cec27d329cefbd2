#!/usr/bin/env bash
# Runs the finite-volume tests (the CVODE FFI wrapper included) under valgrind's memcheck
# and fails on any leak or invalid access. Not part of CI (it takes a few minutes).
#
#   bash crates/fv/valgrind.sh [TEST-FILTER]
#
# The tests are built in release mode with debug info (the workspace's release profile
# keeps line tables), so that memcheck finishes in minutes and still names source lines.
set -euo pipefail
cd "$(dirname "$0")/../.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"

command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 2; }

# Build without running, and collect the test executables of etact-fv.
mapfile -t bins < <(
    cargo test --release -p etact-fv --no-run --message-format=json 2>/dev/null |
        python3 -c '
import json, sys
for line in sys.stdin:
    try:
        m = json.loads(line)
    except ValueError:
        continue
    if m.get("reason") == "compiler-artifact" and m.get("executable") \
            and m["target"]["name"] != "build-script-build" and m["profile"]["test"]:
        print(m["executable"])
'
)
[ "${#bins[@]}" -gt 0 ] || { echo "no test executables built" >&2; exit 2; }

status=0
for bin in "${bins[@]}"; do
    echo "== memcheck: $bin"
    # One test thread: deterministic output, and no false positives from the harness's
    # worker threads still alive at exit. valgrind.supp silences the one allocation of
    # Rust's std that is never freed (the main thread's handle).
    if ! valgrind --tool=memcheck --leak-check=full \
        --show-leak-kinds=definite,indirect,possible --errors-for-leak-kinds=definite,indirect,possible \
        --error-exitcode=1 --quiet --suppressions=crates/fv/valgrind.supp \
        "$bin" --test-threads=1 ${1:+"$1"}; then
        status=1
    fi
done
if [ "$status" -eq 0 ]; then
    echo "valgrind memcheck: no leak or invalid access in the etact-fv tests"
else
    echo "valgrind memcheck: errors reported above" >&2
fi
exit "$status"
