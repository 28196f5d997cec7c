#!/bin/sh
# What the last ctest run in BUILD_DIR did not test, and why: one line each.
#
#   tools/test-summary.sh BUILD_DIR
#
# A test says what it leaves out with an output line starting "SKIP" (the
# whole test, exit 77, or a part of it).  Tests that skip for want of the
# c3d.org sample files are counted on one line; every other reason gets a
# line of its own.  Prints "nothing skipped" when every test ran in full.
set -u
build=${1:?usage: tools/test-summary.sh BUILD_DIR}
log=$build/Testing/Temporary/LastTest.log
if [ ! -f "$log" ]; then
  echo "test summary: no $log (ctest did not run)" >&2
  exit 1
fi

samples=${C3D_SAMPLES:-}
if [ -z "$samples" ] && [ -f "$build/CMakeCache.txt" ]; then
  samples=$(sed -n 's/^C3D_SAMPLES_DIR:PATH=//p' "$build/CMakeCache.txt")
fi

awk -v samples="$samples" '
  # "N/M Testing: NAME" starts a test block in LastTest.log
  /^[0-9]+\/[0-9]+ Testing: / { test = $3; next }
  /^SKIP/ {
    reason = $0
    sub(/^SKIP[^:]*: */, "", reason)
    # the C tests name their case first: "case: reason"
    if (tolower(reason) ~ /sample/) {
      if (!(test in sample_tests)) { sample_tests[test] = 1; nsample++ }
      next
    }
    line = "SKIPPED " test ": " reason
    if (!(line in seen)) { seen[line] = 1; order[++n] = line }
  }
  END {
    for (i = 1; i <= n; i++) print order[i]
    if (nsample > 0)
      printf "SKIPPED %d sample test%s: no sample files at %s (set C3D_SAMPLES)\n",
             nsample, nsample == 1 ? "" : "s", samples
    if (n == 0 && nsample == 0) print "nothing skipped: every test ran in full"
  }' "$log"
