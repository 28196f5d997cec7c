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
for test in json.loads(out).get('tests', []):
    wd = next((p['value'] for p in test.get('properties', []) if p['name'] == 'WORKING_DIRECTORY'),
              None)
    cmd = test.get('command') or []
    if not cmd:
        continue
    # ctest runs a test in its folder of the build: the executable's
    print('\t'.join([test['name'], wd or os.path.dirname(cmd[0])] + cmd))
