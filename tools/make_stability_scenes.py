#!/usr/bin/env python3
"""Writes the stability table's scenes (tests/stability/*.json and
degenerate.gltf): one failure case of docs/architecture.md, "Where methods fail", each, on a 10 x 10
floor of albedo 0.85 seen from (0, 6, 6) unless the case is about the view.
tests/stability/cases.json (hand-written) names them and says why each
method behaves as it does; `lucent bench --stability` renders them.
Needs only the standard library: python3 tools/make_stability_scenes.py"""
import base64
import json
import math
import os
import struct

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "stability")


def point(pos, color=1.0, att=(0, 0, 1)):
    c = color if isinstance(color, list) else [color] * 3
    return {"type": "point", "position": list(pos), "color": c, "attenuation": list(att)}


def floor_scene(lights, size=10.0, offset=(0, 0, 0), camera=None, far=5000):
    ox, oy, oz = offset
    cam = camera or {"position": [0, 6, 6], "target": [0, 0, 0]}
    cam = {"position": [cam["position"][0] + ox, cam["position"][1] + oy, cam["position"][2] + oz],
           "target": [cam["target"][0] + ox, cam["target"][1] + oy, cam["target"][2] + oz],
           "up": cam.get("up", [0, 1, 0]), "fov_y_deg": 60, "near": cam.get("near", 0.1), "far": far}
    moved = []
    for l in lights:
        l = dict(l)
        p = l["position"]
        l["position"] = [p[0] + ox, p[1] + oy, p[2] + oz]
        moved.append(l)
    return {"version": 1, "camera": cam, "ambient": [0.05, 0.05, 0.05], "lights": moved,
            "materials": {"floor": {"base_color": [0.85, 0.85, 0.85]}},
            "surfaces": [{"quad": {"origin": [-size / 2 + ox, oy, size / 2 + oz], "u": [size, 0, 0],
                                   "v": [0, 0, -size]}, "material": "floor"}]}


def overlapping(n):
    # A golden-angle spiral within radius 2, heights 0.8..1.5, colours that
    # sum to 0.25 n: 2 lights stay below saturation, 128 saturate widely.
    lights = []
    for i in range(n):
        r = 2.0 * math.sqrt((i + 0.5) / n)
        a = i * 2.399963229728653
        h = 0.8 + 0.7 * ((i * 7) % 11) / 10.0
        tint = [0.25, 0.25 * (0.8 + 0.2 * (i % 3) / 2), 0.25 * (0.7 + 0.3 * (i % 5) / 4)]
        lights.append(point((r * math.cos(a), h, r * math.sin(a)), tint))
    return floor_scene(lights)


def degenerate_gltf():
    # The 10 x 10 floor as two triangles, plus three that light nothing: one
    # with a repeated index, one with three collinear vertices, one whose
    # corners are the same point.
    pos = [(-5, 0, 5), (5, 0, 5), (5, 0, -5), (-5, 0, -5),
           (0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 3)]
    idx = [0, 1, 2, 0, 2, 3, 0, 0, 1, 4, 5, 6, 7, 7, 7]
    blob = b"".join(struct.pack("<3f", *p) for p in pos)
    ibytes = b"".join(struct.pack("<H", i) for i in idx)
    pad = b"\0" * ((4 - len(ibytes) % 4) % 4)
    data = blob + ibytes + pad
    gltf = {
        "asset": {"version": "2.0", "generator": "lucent tools/make_stability_scenes.py"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.85, 0.85, 0.85, 1]}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0, "mode": 4}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(pos), "type": "VEC3",
             "min": [-5, 0, -5], "max": [5, 0, 5]},
            {"bufferView": 1, "componentType": 5123, "count": len(idx), "type": "SCALAR"}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(blob), "target": 34962},
                        {"buffer": 0, "byteOffset": len(blob), "byteLength": len(ibytes), "target": 34963}],
        "buffers": [{"byteLength": len(data),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
    }
    return gltf


def main():
    os.makedirs(OUT, exist_ok=True)
    scenes = {}
    for name, h in [("h_1", 1), ("h_0.1", 0.1), ("h_0.01", 0.01), ("h_0", 0), ("h_-0.1", -0.1)]:
        scenes[name] = floor_scene([point((0.3, h, 0.2))])
    # E at the floor's centre = c h / d^3 = 1e6 * 1000 / 1000^3 = 1.
    scenes["far"] = floor_scene([point((0, 1000, 0), 1e6)])
    scenes["atten_constant"] = floor_scene([point((0.3, 1, 0.2), 0.8, (1, 0, 0))])
    scenes["atten_linear"] = floor_scene([point((0.3, 1, 0.2), 1.0, (0, 1, 0))])
    scenes["atten_quadratic"] = floor_scene([point((0.3, 2, 0.2), 3.0, (0, 0, 1))])
    scenes["atten_mixed"] = floor_scene([point((0.3, 1.5, 0.2), 1.5, (0.5, 0.3, 0.1))])
    scenes["bright"] = floor_scene([point((0.3, 1, 0.2), 50.0)])
    for n in (2, 8, 32, 128):
        scenes["overlap_%d" % n] = overlapping(n)
    # Looking straight down from 0.6 at the foot of a light 2 up: 480 pixels
    # span 0.69 units, a map texel (2 h U / 128 with U about 8.2) 0.26: about
    # 180 pixels a texel.
    scenes["magnified"] = floor_scene([point((0.3, 2, 0.2), 4.0)],
                                      camera={"position": [0.3, 0.6, 0.2], "target": [0.3, 0, 0.2],
                                              "up": [0, 0, -1], "near": 0.01})
    # A 10 000 x 10 000 floor under a light whose footprint is about 9 wide.
    scenes["huge_surface"] = floor_scene([point((0.3, 0.2, 0.2), 0.04)], size=10000.0,
                                         camera={"position": [0, 3, 3], "target": [0, 0, 0]}, far=20000)
    for n in (1, 100, 2048, 10000):
        scenes["coords_%d" % n] = floor_scene([point((0.3, 1, 0.2))], offset=(n, 0, n))
    scenes["grazing"] = floor_scene([point((0.3, 1, 0.2))],
                                    camera={"position": [0, 0.05, 6], "target": [0, 0, 0]})
    scenes["no_lights"] = floor_scene([])
    empty = floor_scene([])
    empty["surfaces"] = []
    empty["materials"] = {}
    scenes["empty"] = empty
    deg = floor_scene([point((0.3, 1, 0.2))])
    deg["surfaces"] = [{"gltf": "degenerate.gltf"}]
    deg["materials"] = {}
    scenes["degenerate"] = deg
    for name, scene in scenes.items():
        with open(os.path.join(OUT, name + ".json"), "w") as f:
            json.dump(scene, f, indent=1)
            f.write("\n")
    with open(os.path.join(OUT, "degenerate.gltf"), "w") as f:
        json.dump(degenerate_gltf(), f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
