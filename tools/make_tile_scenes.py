#!/usr/bin/env python3
"""Writes the planner goal scenes of docs/planner.md (tests/scenes/tile_*.json, goal_room_low_light.json,
goal_room_still.json):
lights scattered where each lights a small part of a surface, as a user's
room of many lamps would. Seeded, so the files are the same on every run.
Needs only the standard library: python3 tools/make_tile_scenes.py
(--growth FILE writes the growth chart's 20 000-light scene to FILE instead)."""
import json
import math
import os
import random
import sys

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "scenes")
NEGLIGIBLE = 0.5 / 255.0  # lighting/light_math.hpp: the cut-off, over cbrt(lights)


def reach(color, att, lights):
    eps = NEGLIGIBLE / (max(lights, 1) ** (1.0 / 3.0))
    kc, kl, kq = att
    rhs = color / eps - kc
    return (-kl + math.sqrt(kl * kl + 4 * kq * rhs)) / (2 * kq)


def floor_32():
    # 32 inverse-square lights 0.2 to 1.5 over a 20 x 20 floor, colours 0.05
    # to 0.4, each reaching about a tenth of it (kq sets the reach); they
    # orbit in small circles, so they move every frame.
    rng = random.Random(32)
    lights, cover = [], 0.0
    for i in range(32):
        h = rng.uniform(0.2, 1.5)
        color = [round(rng.uniform(0.05, 0.4), 3) for _ in range(3)]
        kq = 25.0
        r = reach(max(color), (0, 0, kq), 32)
        cover += math.pi * max(r * r - h * h, 0) / 400.0
        lights.append({"type": "point", "color": color, "attenuation": [0, 0, kq],
                       "orbit": {"center": [round(rng.uniform(-9, 9), 3), round(h, 3), round(rng.uniform(-9, 9), 3)],
                                 "radius": 0.5, "axis": [0, 1, 0], "period_frames": 60 + i}})
    print("tile_floor_32: footprints cover the floor %.1f times" % cover)
    return {"version": 1,
            "camera": {"position": [0, 14, 14], "target": [0, 0, 0], "fov_y_deg": 60},
            "ambient": [0.05, 0.05, 0.05],
            "lights": lights,
            "materials": {"tiles": {"texture": "../../assets/textures/tiles.png"}},
            "surfaces": [{"quad": {"origin": [-10, 0, 10], "u": [20, 0, 0], "v": [0, 0, -20]},
                          "material": "tiles", "uv_scale": [5, 5]}]}


def small(n):
    # n small quadratic-falloff lights (colours 0.01 to 0.06, 0.1 to 1 above
    # the floor) over a 20 x 20 floor and two 20 x 6 walls; still, as lamps
    # are, but not flagged static.
    rng = random.Random(n)
    lights = []
    for _ in range(n):
        color = [round(rng.uniform(0.01, 0.06), 4) for _ in range(3)]
        att = [1.0, 0.0, round(rng.uniform(300, 1000), 1)]
        lights.append({"type": "point", "color": color, "attenuation": att,
                       "position": [round(rng.uniform(-9.5, 9.5), 3), round(rng.uniform(0.1, 1.0), 3),
                                    round(rng.uniform(-9.5, 9.5), 3)]})
    return {"version": 1,
            "camera": {"position": [0, 9, 16], "target": [0, 0, -2], "fov_y_deg": 60},
            "ambient": [0.08, 0.08, 0.08],
            "lights": lights,
            "materials": {"floor": {"base_color": [0.8, 0.8, 0.8]}, "wall": {"base_color": [0.7, 0.65, 0.6]}},
            "surfaces": [
                {"quad": {"origin": [-10, 0, 10], "u": [20, 0, 0], "v": [0, 0, -20]}, "material": "floor"},
                {"quad": {"origin": [-10, 0, -10], "u": [20, 0, 0], "v": [0, 6, 0]}, "material": "wall"},
                {"quad": {"origin": [-10, 0, 10], "u": [0, 0, -20], "v": [0, 6, 0]}, "material": "wall"}]}


def room(change):
    # goal_room_static with one change: the goals of a light just over the
    # floor in an all-static room, and of a still light not flagged static.
    with open(os.path.join(OUT, "goal_room_static.json")) as f:
        scene = json.load(f)
    change(scene["lights"])
    return scene


def low_light(lights):
    lights[2]["position"] = [0, 0.05, 1.5]


def still_light(lights):
    lights[0]["static"] = False


def growth(n):
    # n small lights orbiting just over a 20 x 20 floor (each reaching about
    # 0.5 of it): the growth chart's scene, swept by `bench --lights`.
    rng = random.Random(n)
    lights = []
    for i in range(n):
        h = rng.uniform(0.1, 0.6)
        lights.append({"type": "point", "color": [0.03, 0.03, 0.03], "attenuation": [1, 0, 600],
                       "orbit": {"center": [round(rng.uniform(-9.5, 9.5), 3), round(h, 3), round(rng.uniform(-9.5, 9.5), 3)],
                                 "radius": 0.3, "axis": [0, 1, 0], "period_frames": 100 + i % 50}})
    return {"version": 1, "camera": {"position": [0, 14, 14], "target": [0, 0, 0], "fov_y_deg": 60},
            "ambient": [0.05, 0.05, 0.05], "lights": lights,
            "materials": {"floor": {"base_color": [0.8, 0.8, 0.8]}},
            "surfaces": [{"quad": {"origin": [-10, 0, 10], "u": [20, 0, 0], "v": [0, 0, -20]}, "material": "floor"}]}


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--growth":
        # Too large to keep in the repository (20 000 lights): written where asked.
        with open(sys.argv[2], "w") as f:
            json.dump(growth(20000), f)
        return
    for name, scene in (("tile_floor_32", floor_32()), ("tile_small_2000", small(2000)),
                        ("goal_room_low_light", room(low_light)), ("goal_room_still", room(still_light))):
        with open(os.path.join(OUT, name + ".json"), "w") as f:
            json.dump(scene, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
