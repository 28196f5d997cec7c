#!/usr/bin/env python3
"""The tests of a ctest label in a configured build, one a line:
NAME<TAB>WORKING_DIRECTORY<TAB>COMMAND (arguments joined by tabs).

    .ci/ctest-list.py BUILD LABEL

The valgrind and TSan runs take their lists from the labels the tests'
CMakeLists give (c3d_add_test), so no list is kept by hand.
"""
import json
import os
import subprocess
import sys

build, label = sys.argv[1], sys.argv[2]
out = subprocess.run(['ctest', '--show-only=json-v1', '-L', '^%s$' % label], cwd=build,
                     check=True, capture_output=True, text=True).stdout
# ctest prints where it looked for executables not built yet before the
# JSON: the object starts at the first line that opens one
start = 0 if out.startswith('{') else out.find('\n{') + 1
for test in json.loads(out[start:]).get('tests', []):
    wd = next((p['value'] for p in test.get('properties', []) if p['name'] == 'WORKING_DIRECTORY'),
              None)
    cmd = test.get('command') or []  # none when the test is not built yet
    # ctest runs a test in its folder of the build: the executable's
    print('\t'.join([test['name'], wd or (os.path.dirname(cmd[0]) if cmd else build)] + cmd))
