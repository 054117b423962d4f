#!/usr/bin/env python3
"""Writes scenes/hair.json: three locks of hair hanging from a bar, fibres of the hair model
(docs/materials.md, hair): a blonde and a brown one of melanin, and a red one given by its
colour; the last one curls. Each strand is a chain of cubic Bezier segments, a tube once
loaded. Run from the repository's root: python3 scenes/generators/hair.py"""
import json
import math
import random

random.seed(11)
STRANDS = 450
SEGMENTS = 3
LENGTH = 1.25
TOP = 1.55


def strand(cx, curl):
    """Control points of one strand of a lock centred at x = cx: it leaves the bar at a random
    place along a short arc, falls, spreads a little and, when curl > 0, winds about its axis."""
    a = random.uniform(-1, 1)
    x0 = cx + 0.12 * a
    z0 = random.uniform(-0.04, 0.04)
    spread = random.gauss(0, 0.05)
    phase = random.uniform(0, 2 * math.pi)
    length = LENGTH * random.uniform(0.85, 1.0)
    pts = []
    n = 3 * SEGMENTS + 1
    for i in range(n):
        t = i / (n - 1)
        y = TOP - length * t
        # Falling outwards from the bar, the ends swinging forward.
        x = x0 + (0.5 * a * 0.08 + spread) * t ** 1.5
        z = z0 + 0.06 * t * t
        if curl > 0:
            r = curl * t ** 0.7
            x += r * math.cos(phase + 10 * t)
            z += r * math.sin(phase + 10 * t)
        pts.append([round(x, 5), round(y, 5), round(z, 5)])
    return pts


locks = [
    ("blonde", -0.65, 0.0, {"eumelanin": 0.3}),
    ("brown", 0.0, 0.0, {"eumelanin": 1.3}),
    ("red", 0.65, 0.07, {"reflectance": [0.55, 0.16, 0.06]}),
]

scene = {
    "comment": "Hair (materials.md, hair): three locks of 450 strands each, fibres of pbrt-v4's hair model "
               "(Chiang et al. 2016): blonde (eumelanin 0.3), brown (eumelanin 1.3) and a red curling lock given by its colour; "
               "under a square light above to the right and the studio environment (Poly Haven's Studio Small 03, CC0). Written by scenes/generators/hair.py.",
    "render": {"resolution": [480, 400], "spp": 128, "max_depth": 24},
    "camera": {"fov": 34, "look_at": {"eye": [0, 1.05, 3.6], "target": [0, 0.9, 0]}},
    "materials": [
        {"name": "backdrop", "type": "lambertian", "albedo": [0.35, 0.36, 0.4]},
        {"name": "bar", "type": "conductor", "metal": "Al", "roughness": 0.2},
    ],
    "shapes": [
        {"type": "quad", "corner": [-4, -2, -0.8], "edge_u": [8, 0, 0], "edge_v": [0, 6, 0], "material": "backdrop"},
        {"type": "curves", "material": "bar", "width": 0.06,
         "strands": [[[-1.1, TOP + 0.03, 0], [-0.4, TOP + 0.03, 0], [0.4, TOP + 0.03, 0], [1.1, TOP + 0.03, 0]]]},
        {"type": "quad", "corner": [1.2, 3.2, 1.4], "edge_u": [0.8, 0, 0], "edge_v": [0, -0.4, 0.7],
         "emission": {"radiance": 6}},
    ],
    "lights": [
        {"type": "infinite", "file": "hdr/studio_small_03_1k.hdr", "scale": 0.35,
         "transform": {"rotate": {"axis": [0, 1, 0], "angle": 200}}},
    ],
}
for name, cx, curl, colour in locks:
    scene["materials"].append(dict({"name": name, "type": "hair", "beta_m": 0.25, "beta_n": 0.3}, **colour))
    scene["shapes"].append({"type": "curves", "material": name, "width": 0.0045,
                            "strands": [strand(cx, curl) for _ in range(STRANDS)]})

with open("scenes/hair.json", "w") as f:
    json.dump(scene, f, separators=(",", ":"))
    f.write("\n")
