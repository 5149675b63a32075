#!/usr/bin/env python3
# Street poses around a baked folder: 20 m outside each side of its grid, the eye 1.7 m above the
# baked ground height, looking in, pitch +5 (citybench --path format). For small samples whose automatic
# street walk sees no building. Usage: scripts/outside_poses.py BAKED_FOLDER > poses.txt
# (On a sloping terrain the eye may end up under the ground: check the frames.)
import json, sys
m = json.load(open(sys.argv[1] + '/manifest.json'))
g = m['grid']; o = m['origin']; gy = m['groundHeight']
x0 = o[0] + g['originX']; z0 = o[2] + g['originZ']
x1 = x0 + g['cellsX'] * g['cellSize']; z1 = z0 + g['cellsZ'] * g['cellSize']
cx, cz = (x0 + x1) / 2, (z0 + z1) / 2
y = o[1] + gy + 1.7
for (x, z, yaw) in [(cx, z0 - 20, 90), (cx, z1 + 20, 270), (x0 - 20, cz, 0), (x1 + 20, cz, 180)]:
    print('%.3f %.3f %.3f %g 5' % (x, y, z, yaw))
