#!/usr/bin/env python3
"""Writes scenes/meshes/torus-knot.ply: a (2,3) torus knot tube, binary little-endian PLY
with per-vertex normals. Run from the repository root: python3 tools/make_torus_knot.py"""
import math, struct

P, Q = 2, 3           # knot winding numbers
SEG, SIDES = 240, 16  # samples along the knot, around the tube
R, r, TUBE = 1.0, 0.4, 0.18

def knot(t):
    phi = t * 2 * math.pi
    rr = R + r * math.cos(Q * phi)
    return (rr * math.cos(P * phi), r * math.sin(Q * phi), rr * math.sin(P * phi))

def sub(a, b): return (a[0]-b[0], a[1]-b[1], a[2]-b[2])
def cross(a, b): return (a[1]*b[2]-a[2]*b[1], a[2]*b[0]-a[0]*b[2], a[0]*b[1]-a[1]*b[0])
def norm(a):
    l = math.sqrt(sum(c*c for c in a)); return tuple(c/l for c in a)

verts, normals, faces = [], [], []
for i in range(SEG):
    t = i / SEG
    c = knot(t)
    tangent = norm(sub(knot(t + 1e-4), knot(t - 1e-4)))
    side = norm(cross(tangent, (0.0, 1.0, 0.0)))
    up = cross(side, tangent)
    for j in range(SIDES):
        a = 2 * math.pi * j / SIDES
        n = tuple(math.cos(a) * side[k] + math.sin(a) * up[k] for k in range(3))
        verts.append(tuple(c[k] + TUBE * n[k] for k in range(3)))
        normals.append(n)
for i in range(SEG):
    for j in range(SIDES):
        a = i * SIDES + j
        b = ((i + 1) % SEG) * SIDES + j
        c = ((i + 1) % SEG) * SIDES + (j + 1) % SIDES
        d = i * SIDES + (j + 1) % SIDES
        faces.append((a, b, c)); faces.append((a, c, d))

with open("scenes/meshes/torus-knot.ply", "wb") as f:
    f.write(b"ply\nformat binary_little_endian 1.0\n")
    f.write(b"comment (2,3) torus knot tube made by tools/make_torus_knot.py\n")
    f.write(("element vertex %d\n" % len(verts)).encode())
    for p in ("x", "y", "z", "nx", "ny", "nz"):
        f.write(("property float %s\n" % p).encode())
    f.write(("element face %d\n" % len(faces)).encode())
    f.write(b"property list uchar int vertex_indices\nend_header\n")
    for v, n in zip(verts, normals):
        f.write(struct.pack("<6f", *v, *n))
    for tri in faces:
        f.write(struct.pack("<B3i", 3, *tri))
print(len(verts), "vertices,", len(faces), "triangles")
