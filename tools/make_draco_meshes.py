"""Writes the repository's own Draco meshes, tests/data/draco/own/, so that
the Draco tests run on a bare clone (docs/testing.md, "Without ../shared").

Each mesh is an OBJ written here (the ground truth) and encoded by Debian's
real encoder, /usr/bin/draco_encoder (package draco), with the options in
its file name; nothing of lucent's makes them. A UV sphere and a torus
(curved, with normals and texture coordinates), a flat hexagon fan, and the
sphere as a point cloud (which the loader must refuse) and without its
texture coordinates.

Usage: python3 tools/make_draco_meshes.py   (rewrites the folder; deterministic)
"""
import math
import os
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
OUT = os.path.join(ROOT, "tests", "data", "draco", "own")
ENCODER = "/usr/bin/draco_encoder"


def sphere(rings=12, segments=16, r=1.0):
    v, vt, vn, f = [], [], [], []
    for i in range(rings + 1):
        th = math.pi * i / rings
        for j in range(segments + 1):
            ph = 2 * math.pi * j / segments
            n = (math.sin(th) * math.cos(ph), math.cos(th), math.sin(th) * math.sin(ph))
            v.append(tuple(r * c for c in n))
            vn.append(n)
            vt.append((j / segments, 1 - i / rings))
    w = segments + 1
    for i in range(rings):
        for j in range(segments):
            a, b, c, d = i * w + j, i * w + j + 1, (i + 1) * w + j + 1, (i + 1) * w + j
            if i > 0:
                f.append((a, b, c))
            if i < rings - 1:
                f.append((a, c, d))
    return v, vt, vn, f


def torus(rings=24, segments=12, big=1.0, small=0.35):
    v, vt, vn, f = [], [], [], []
    for i in range(rings):
        u = 2 * math.pi * i / rings
        for j in range(segments):
            t = 2 * math.pi * j / segments
            n = (math.cos(t) * math.cos(u), math.sin(t), math.cos(t) * math.sin(u))
            c = (big * math.cos(u), 0.0, big * math.sin(u))
            v.append(tuple(c[k] + small * n[k] for k in range(3)))
            vn.append(n)
            vt.append((i / rings, j / segments))
    for i in range(rings):
        for j in range(segments):
            a = i * segments + j
            b = ((i + 1) % rings) * segments + j
            c = ((i + 1) % rings) * segments + (j + 1) % segments
            d = i * segments + (j + 1) % segments
            f += [(a, b, c), (a, c, d)]
    return v, vt, vn, f


def hexagon():
    v = [(0.0, 0.0, 0.0)] + [(math.cos(k * math.pi / 3), 0.0, -math.sin(k * math.pi / 3)) for k in range(6)]
    vt = [((p[0] + 1) / 2, (1 - p[2]) / 2) for p in v]
    vn = [(0.0, 1.0, 0.0)] * 7
    f = [(0, k, k % 6 + 1) for k in range(1, 7)]
    return v, vt, vn, f


def obj_text(mesh):
    v, vt, vn, f = mesh
    lines = ["# tools/make_draco_meshes.py"]
    lines += ["v %.6f %.6f %.6f" % p for p in v]
    lines += ["vt %.6f %.6f" % t for t in vt]
    lines += ["vn %.6f %.6f %.6f" % n for n in vn]
    lines += ["f " + " ".join("%d/%d/%d" % (i + 1, i + 1, i + 1) for i in tri) for tri in f]
    return "\n".join(lines) + "\n"


def encode(obj, out, args):
    r = subprocess.run([ENCODER, "-i", obj, "-o", out] + args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    if r.returncode != 0 or not os.path.exists(out):
        sys.exit("make_draco_meshes: draco_encoder failed on %s: %s" % (obj, r.stdout.decode(errors="replace")))


def main():
    if not os.access(ENCODER, os.X_OK):
        sys.exit("make_draco_meshes: needs %s (Debian package draco)" % ENCODER)
    os.makedirs(OUT, exist_ok=True)
    for name in os.listdir(OUT):
        os.remove(os.path.join(OUT, name))
    meshes = {"sphere": sphere(), "torus": torus(), "hexagon": hexagon()}
    for name, mesh in meshes.items():
        with open(os.path.join(OUT, name + ".obj"), "w") as fh:
            fh.write(obj_text(mesh))
    o = lambda n: os.path.join(OUT, n)
    encode(o("sphere.obj"), o("sphere.edgebreaker.cl10.drc"), ["-cl", "10"])
    encode(o("sphere.obj"), o("sphere.sequential.cl0.qp14.drc"), ["-cl", "0", "-qp", "14"])
    encode(o("torus.obj"), o("torus.cl7.drc"), ["-cl", "7"])
    encode(o("hexagon.obj"), o("hexagon.cl7.drc"), ["-cl", "7"])
    encode(o("sphere.obj"), o("sphere_points.drc"), ["-point_cloud"])
    # Without texture coordinates, for the bit-flip test: libdraco 1.5.5 reads a
    # flipped count of texture-coordinate orientations unchecked and decodes
    # that many bits (up to 2^31, seconds; tests/data/draco/README.md).
    encode(o("sphere.obj"), o("sphere_no_uv.cl10.drc"), ["-cl", "10", "--skip", "TEX_COORD"])


if __name__ == "__main__":
    main()
