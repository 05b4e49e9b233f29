#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
# Writes the multi-frame seeds of analysis/fuzz/corpus used by the reliability fuzz
# (analysis.reliability_fuzz): small dumps with image flags, scaled, unwrapped and
# triclinic coordinates, a gzip'ed one, and a fracture log. First byte of a dump seed:
# 0 text, 1 gzip, 2 binary (as in fuzz_dump_reader.cpp); frac_* files are fracture logs.
# The strain-dump seed (particles_*) is made by running bondgran-analyze on
# text_strain_image (see reliability_fuzz.cpp). Deterministic (fixed seed).
import gzip, os, random, sys

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "corpus")
rnd = random.Random(15)
N = (3, 3, 2)
base = []
for k in range(N[2]):
    for j in range(N[1]):
        for i in range(N[0]):
            base.append([i + 0.5 + rnd.uniform(-0.1, 0.1), j + 0.5 + rnd.uniform(-0.1, 0.1),
                         k + 0.5 + rnd.uniform(-0.1, 0.1)])
L = (3.0, 3.0, 2.0)

def frames(cols, steps, tri=False):
    s = ""
    for n, step in enumerate(steps):
        g = 1e-3 * n
        s += "ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ATOMS\n%d\n" % (step, len(base))
        if tri:
            s += "ITEM: BOX BOUNDS xy xz yz pp pp ff\n0 3.3 0.3\n0 3 0\n0 2 0\n"
        else:
            s += "ITEM: BOX BOUNDS pp pp ff\n0 3\n0 3\n0 2\n"
        s += "ITEM: ATOMS " + " ".join(cols) + "\n"
        for a, p in enumerate(base):
            x = [p[0] + g * p[2], p[1], p[2] * (1 - g)]
            im = [0, 0, 0]
            if a % 5 == 0 and "ix" in cols:  # wrapped into the box, image flag +1
                im[0] = -1 if n % 2 else 1
                x[0] -= im[0] * L[0]
            v = {"id": str(a + 1), "type": str(1 + a % 2), "radius": "0.45",
                 "x": "%.6f" % x[0], "y": "%.6f" % x[1], "z": "%.6f" % x[2],
                 "xu": "%.6f" % (p[0] + g * p[2]), "yu": "%.6f" % p[1], "zu": "%.6f" % x[2],
                 "xs": "%.6f" % (x[0] / L[0]), "ys": "%.6f" % (x[1] / L[1]), "zs": "%.6f" % (x[2] / L[2]),
                 "ix": str(im[0]), "iy": "0", "iz": "0", "vx": "0.1"}
            s += " ".join(v[c] for c in cols) + "\n"
    return s

def put(name, data):
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)

put("text_strain_image", b"\0" + frames(["id", "type", "x", "y", "z", "ix", "iy", "iz", "radius"],
                                        [0, 1000, 2000]).encode())
put("text_strain_scaled", b"\0" + frames(["id", "type", "xs", "ys", "zs", "ix", "iy", "iz"],
                                         [0, 500, 1000]).encode())
put("text_strain_triclinic_unwrapped", b"\0" + frames(["id", "type", "xu", "yu", "zu", "vx"],
                                                      [100, 200], tri=True).encode())
put("gz_strain_two_frames", b"\1" + gzip.compress(frames(["id", "type", "x", "y", "z", "radius"],
                                                         [0, 10]).encode(), 6, mtime=0))
log = ("# bondgran/fracture events, fix frac group all, units si\n"
       "# columns: step time id1 id2 mode x y z nx ny nz fn fs d0 energy\n"
       "# mode 1 = tensile, 2 = shear\n")
for e in range(12):
    step = 100 * (e + 1) + (e % 3)
    log += "%d %.3f %d %d %d %.4f %.4f %.4f 1 0 0 %.3e %.3e 1.0 %.3e\n" % (
        step, step * 1e-4, e + 1, e + 2, 1 + e % 2, rnd.uniform(0, 3), rnd.uniform(0, 3),
        rnd.uniform(0, 2), 1e3 * (e + 1), 5e2 * e, 1e-3 * (e + 1))
log += "# bondgran/fracture events, fix frac group all, units si (restart)\n"
log += "# columns: step time id1 id2 mode x y z nx ny nz fn fs d0 energy\n"
log += "1100 0.11 40 41 2 1.0 1.0 1.0 0 0 1 10 20 1.0 0.5\n"
put("frac_log", log.encode())
