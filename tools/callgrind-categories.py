#!/usr/bin/env python3
"""Sums callgrind's exclusive instruction counts per function into the categories of the
README's "Where the time goes" table (code inlined into the integrator or the render loop goes
by its source file), and divides by the number of samples rendered.

usage: tools/callgrind-categories.py CALLGRIND_OUT SAMPLES
  e.g. valgrind --tool=callgrind --callgrind-out-file=cg.out target/profiling/nyquist render \
           scenes/simple-open.pbrt --resolution 64x64 --spp 256 -o /tmp/x.exr --threads 1 --quiet
       tools/callgrind-categories.py cg.out 1048576
(build with `cargo build --profile profiling` so that callgrind sees source files)."""
import re, subprocess, sys
out = subprocess.run(["callgrind_annotate", "--threshold=100", "--auto=no", "--inclusive=no", sys.argv[1]],
                     capture_output=True, text=True).stdout
# Only the per-function table (after its "file:function" header).
out = out.split("file:function", 1)[1]
samples = int(sys.argv[2])
rules = [
    ("spatial light distribution set-up (once per voxel)", r"Once::call_once|once_lock|OnceLock|Spatial::compute|radical_inverse"),
    ("BVH traversal + primitive tests", r"accel::|intersect_triangle|Sphere::hit|TriRay"),
    ("hit record (interaction, normals, ray offset)", r"interaction|offset_ray|spawn_ray|orient|Placement|phi_of|atan2|acos"),
    ("BSDF sample/eval", r"bxdf::|Bxdf|Bsdf::|cosine_sample|concentric|sincos"),
    ("light sampling + MIS", r"lights::|Light|sample_toward|pdf_toward|sample_prepared|Distribution|unoccluded|power_heuristic|light_sample_v4|sample_one_light|estimate_direct|area_to_solid"),
    ("BSDF setup (material, textures, differentials)", r"materials::|Material|textures::|Texture|differentials|Scene::bsdf"),
    ("camera", r"camera::|Camera"),
    ("sampler", r"nyquist_sampling|Sampler|Pcg|hash_keys|rng::"),
    ("film splat + filter", r"film::|Film|filter::|Filter"),
    ("integrator logic", r"integrators::|Integrator"),
    ("render loop", r"render::|render\.rs|tile_loop|FnMut<A> for &F"),
    ("struct copies/zeroing (memcpy/memset)", r"memcpy|memset|memmove"),
    ("libm", r"libm|floorf|ceilf|sinf|cosf|expf|logf|powf"),
    ("image output (exr/png)", r"exr::|png::|image::"),
    ("allocation", r"malloc|free|alloc::|realloc"),
]
path_rules = [
    ("BVH traversal + primitive tests", r"accel/"),
    ("hit record (interaction, normals, ray offset)", r"interaction\.rs|shapes/"),
    ("BSDF sample/eval", r"bxdf/"),
    ("light sampling + MIS", r"lights/"),
    ("BSDF setup (material, textures, differentials)", r"materials/|textures/|differentials|render/src/scene\.rs"),
    ("camera", r"camera"),
    ("sampler", r"sampling/"),
    ("film splat + filter", r"film|filter"),
    ("integrator logic", r"integrators/|spectrum\.rs|glam|core/src"),
    ("render loop", r"render\.rs|tile_loop\.rs"),
]
cat = {}
total = 0
for line in out.splitlines():
    m = re.match(r"\s*([\d,]+) \([ \d.]+%\)\s+(.*)", line)
    if not m or "PROGRAM TOTALS" in line:
        continue
    n = int(m.group(1).replace(",", ""))
    name = m.group(2)
    total += n
    # Code inlined into the integrator or the render loop: go by its source file.
    file, _, func = name.partition(":")
    if re.search(r"Integrator>?::li|LaneTracer>?::pixel|TileLoop>?::tile|FnMut<A> for &F", func):
        for c, rx in path_rules:
            if re.search(rx, file):
                name = c
                break
    for c, rx in rules:
        if name == c or re.search(rx, name):
            cat[c] = cat.get(c, 0) + n
            break
    else:
        cat["other"] = cat.get("other", 0) + n
print("| category | instructions | share | per sample |")
print("|---|---:|---:|---:|")
for c, n in sorted(cat.items(), key=lambda x: -x[1]):
    print(f"| {c} | {n/1e6:.1f} M | {100*n/total:.1f} % | {n/samples:.0f} |")
print(f"| total | {total/1e6:.1f} M | 100 % | {total/samples:.0f} |")
