#!/usr/bin/python3
"""A trial for the viewer's speed measurement: c3dtool synth (P markers,
8 analog channels a plate) with FORCE_PLATFORM parameters added for
4 type-2 plates under the markers, through the Python binding.

    PYTHONPATH=BUILD/python make_trial.py C3DTOOL OUT.c3d FRAMES [POINTS]
"""
import subprocess
import sys

import numpy as np
import libc3d

tool, out, frames = sys.argv[1], sys.argv[2], int(sys.argv[3])
points = int(sys.argv[4]) if len(sys.argv) > 4 else 200
subprocess.run([tool, 'synth', out, '--points', str(points), '--frames', str(frames),
                '--analog', '32', '--samples', '10'], check=True)
f = libc3d.open(out)
xyz = np.array(f.points, copy=True)
centre = np.nanmean(xyz.reshape(-1, 3), axis=0)
del xyz
plates = 4
# 600 x 400 mm plates side by side along X, centred under the markers
corners = np.zeros((3, 4, plates))
for k in range(plates):
    x0 = centre[0] + (k - plates / 2) * 600
    quad = [(x0 + 600, centre[1] + 200), (x0, centre[1] + 200), (x0, centre[1] - 200), (x0 + 600, centre[1] - 200)]
    for c, (x, y) in enumerate(quad):
        corners[:, c, k] = (x, y, 0)
channels = np.array([[8 * k + c + 1 for c in range(6)] for k in range(plates)]).T
f.set_param('FORCE_PLATFORM:USED', plates, type='int16')
f.set_param('FORCE_PLATFORM:TYPE', np.array([2] * plates), type='int16')
f.set_param('FORCE_PLATFORM:ZERO', np.array([0, 0]), type='int16')
f.set_param('FORCE_PLATFORM:CHANNEL', channels, type='int16')
f.set_param('FORCE_PLATFORM:CORNERS', corners.astype(np.float32), type='float')
f.set_param('FORCE_PLATFORM:ORIGIN', np.tile([[0.0], [0.0], [-40.0]], (1, plates)).astype(np.float32), type='float')
f.save(out)
