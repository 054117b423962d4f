#!/usr/bin/env python3
"""Writes scenes/smoke-cloud.json: a billowing cloud of smoke in a voxel grid, its density a
few soft blobs roughened by value noise, with a glowing core (an emission-scale grid) near its
base. Run from the repository's root: python3 scenes/generators/smoke-cloud.py"""
import json
import math
import random

NX, NY, NZ = 32, 36, 32
LO, HI = [-1.0, 0.0, -1.0], [1.0, 2.2, 1.0]

random.seed(5)
LATTICE = 9
noise_table = [random.random() for _ in range(LATTICE ** 3)]


def value_noise(x, y, z):
    """Trilinear value noise on a periodic lattice."""
    xi, yi, zi = math.floor(x), math.floor(y), math.floor(z)
    fx, fy, fz = x - xi, y - yi, z - zi
    fx, fy, fz = (f * f * (3 - 2 * f) for f in (fx, fy, fz))

    def at(i, j, k):
        return noise_table[((i % LATTICE) * LATTICE + (j % LATTICE)) * LATTICE + (k % LATTICE)]

    def lerp(t, a, b):
        return a + t * (b - a)

    return lerp(fz,
                lerp(fy, lerp(fx, at(xi, yi, zi), at(xi + 1, yi, zi)), lerp(fx, at(xi, yi + 1, zi), at(xi + 1, yi + 1, zi))),
                lerp(fy, lerp(fx, at(xi, yi, zi + 1), at(xi + 1, yi, zi + 1)),
                     lerp(fx, at(xi, yi + 1, zi + 1), at(xi + 1, yi + 1, zi + 1))))


def fbm(x, y, z):
    return sum(value_noise(x * 2 ** o, y * 2 ** o, z * 2 ** o) / 2 ** o for o in range(4)) / 1.875


BLOBS = [((0.0, 0.45, 0.0), 0.45), ((0.25, 0.95, 0.1), 0.42), ((-0.2, 1.35, -0.1), 0.38),
         ((0.1, 1.75, 0.05), 0.3), ((-0.35, 0.7, 0.25), 0.3)]


def density(p):
    shape = sum(math.exp(-sum((a - b) ** 2 for a, b in zip(p, c)) / (r * r)) for c, r in BLOBS)
    d = shape * (0.35 + 1.3 * fbm(p[0] * 2.2 + 3, p[1] * 2.2, p[2] * 2.2 + 1)) - 0.25
    return max(0.0, d)


def glow(p):
    return math.exp(-(p[0] ** 2 + (p[1] - 0.35) ** 2 + p[2] ** 2) / 0.06)


dens, emit = [], []
for k in range(NZ):
    for j in range(NY):
        for i in range(NX):
            p = [LO[a] + (HI[a] - LO[a]) * (n + 0.5) / m for a, n, m in ((0, i, NX), (1, j, NY), (2, k, NZ))]
            dens.append(round(density(p), 3))
            emit.append(round(glow(p), 3))

scene = {
    "comment": "A cloud of smoke in a 32x36x32 voxel grid (scenes/generators/smoke-cloud.py), lit by a sphere light and an environment map, with a glowing core near its base: delta tracking through a majorant grid, ratio-tracked shadow rays (docs/rendering.md, \"Participating media\").",
    "render": {"resolution": [480, 480], "spp": 128, "max_depth": 16},
    "media": [{
        "name": "smoke", "sigma_a": 0.8, "sigma_s": [13, 13.5, 14], "g": 0.35, "emission": [8, 2.4, 0.5],
        "grid": {"resolution": [NX, NY, NZ], "min": LO, "max": HI, "density": dens, "emission_scale": emit}}],
    "camera": {"fov": 34, "medium": "smoke", "look_at": {"eye": [0, 1.4, 4.6], "target": [0, 1.0, 0]}},
    "materials": [
        {"name": "floor", "type": "lambertian", "albedo": {"type": "checkerboard", "colors": [0.6, 0.2], "scale": 4}}],
    "shapes": [
        {"type": "quad", "corner": [-4, 0, 4], "edge_u": [8, 0, 0], "edge_v": [0, 0, -8], "material": "floor"},
        {"comment": "the key light, high on the left", "type": "sphere", "center": [-3, 4, 1.5], "radius": 0.4,
         "emission": {"radiance": 150}}],
    "lights": [{"type": "infinite", "file": "hdr/studio_small_03_1k.hdr", "scale": 0.006,
                "transform": {"rotate": {"axis": [0, 1, 0], "angle": 60}}}],
}

with open("scenes/smoke-cloud.json", "w") as f:
    text = json.dumps(scene, separators=(", ", ": "))
    f.write(text + "\n")
