"""nyquist against Mitsuba 3 on issue 17's scenes: run by tools/mitsuba-compare.

The scenes are scenes/simple-open.pbrt (a diffuse sphere), scenes/mesh-open.pbrt (the diffuse
torus-knot mesh, 7,680 triangles, from scenes/meshes/torus-knot.ply), both on a diffuse ground
quad under a one-sided quad area light, and scenes/closed-box.pbrt (a diffuse sphere in a
closed diffuse room under a small quad light: no path escapes), for nyquist, and the Mitsuba
scene dicts below, built to match them: the same camera and shapes, the independent sampler, a
box filter, and path tracing to the same depth (pbrt's maxdepth 5 = 5 bounces = Mitsuba's
max_depth 6, which counts the camera segment). Times are render times only: nyquist's tile loop
(from its summary line, after one warm-up render) and mi.render after one warm-up render per
variant (so llvm's JIT compilation is excluded); runs alternate between the renderers. The
images must agree in their whole-image mean within --tolerance.

Both renderers run the same estimator: the scene files ask for `"string mis" "pbrt-v4"` (the
continuation ray is the BSDF side of next-event estimation's MIS, as in Mitsuba's `path`), and
Mitsuba's `rr_depth` is 4 so that both play Russian roulette from the fourth bounce on with
the same survival probability (min(0.95, largest throughput component); pbrt-v3's rule, which
the files keep); and the files choose between the light quad's two triangles (two lights in
pbrt) uniformly, as Mitsuba samples its one mesh emitter (triangles by area: equal here). nyquist
is also timed with pbrt-v3's estimator, for reference: `mis` pbrt-v3 (a BSDF sample of its own for
every light sample) and the `spatial` light choice (per voxel of the scene, pbrt-v3's default).
"""

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import mitsuba as mi
import numpy as np

# Per scene: the nyquist file, the camera (origin, target, field of view of the shorter side), the shapes of
# the Mitsuba dict (a function of `diffuse`, which makes a diffuse BSDF of an RGB reflectance),
# and the samples per pixel unless --spp says otherwise.
SCENES = {
    "simple-open": {
        "file": "scenes/simple-open.pbrt",
        "camera": ([0, 2.2, 7], [0, 0.7, 0], 35.0),
        "shapes": lambda diffuse: open_scene(diffuse, {
            "type": "sphere",
            "center": [0, 1, 0],
            "radius": 1.0,
            "bsdf": diffuse([0.7, 0.3, 0.2]),
        }),
        "spp": 64,
    },
    "mesh-open": {
        "file": "scenes/mesh-open.pbrt",
        "camera": ([0, 2.6, 6.5], [0, 0.6, 0], 35.0),
        "shapes": lambda diffuse: open_scene(diffuse, {
            "type": "ply",
            "filename": "scenes/meshes/torus-knot.ply",
            "to_world": mi.ScalarTransform4f().translate([0, 0.62, 0]),
            "bsdf": diffuse([0.2, 0.4, 0.7]),
        }),
        "spp": 64,
    },
    # Every path stays in the room, so this one times bounces: 16 spp give about the open
    # scenes' render times.
    "closed-box": {
        "file": "scenes/closed-box.pbrt",
        "camera": ([0, 1, 2.7], [0, 0.8, 0], 50.0),
        "shapes": lambda diffuse: closed_box(diffuse),
        "spp": 16,
    },
}


def rectangle(ops, bsdf, emitter=None):
    """Mitsuba's rectangle ([-1,1]^2 in z = 0, normal +z) moved by `ops` (see `transform`)."""
    r = {"type": "rectangle", "to_world": transform(ops), "bsdf": bsdf}
    if emitter:
        r["emitter"] = emitter
    return r


def open_scene(diffuse, obj):
    """The open scenes: `obj` on a 20 x 20 ground quad under a 1.6 x 1.6 quad light at height 4."""
    return {
        "light": rectangle([("translate", ([0, 4, 0],)), ("rotate", ([1, 0, 0], 90)), ("scale", ([0.8, 0.8, 1],))],
                           diffuse([0, 0, 0]),
                           {"type": "area", "radiance": {"type": "rgb", "value": [8, 8, 8]}}),
        "ground": rectangle([("rotate", ([1, 0, 0], -90)), ("scale", ([10, 10, 1],))], diffuse([0.5, 0.5, 0.5])),
        "object": obj,
    }


def closed_box(diffuse):
    """scenes/closed-box.pbrt: the room x in [-1,1], y in [0,2], z in [-1,3], walls facing in."""
    grey = diffuse([0.6, 0.6, 0.6])
    return {
        "light": rectangle([("translate", ([0, 1.98, 0.2],)), ("rotate", ([1, 0, 0], 90)), ("scale", ([0.3, 0.3, 1],))],
                           diffuse([0, 0, 0]),
                           {"type": "area", "radiance": {"type": "rgb", "value": [12, 12, 12]}}),
        "floor": rectangle([("translate", ([0, 0, 1],)), ("rotate", ([1, 0, 0], -90)), ("scale", ([1, 2, 1],))], grey),
        "ceiling": rectangle([("translate", ([0, 2, 1],)), ("rotate", ([1, 0, 0], 90)), ("scale", ([1, 2, 1],))], grey),
        "back": rectangle([("translate", ([0, 1, -1],))], grey),
        "front": rectangle([("translate", ([0, 1, 3],)), ("rotate", ([0, 1, 0], 180))], grey),
        "left": rectangle([("translate", ([-1, 1, 1],)), ("rotate", ([0, 1, 0], 90)), ("scale", ([2, 1, 1],))],
                          diffuse([0.6, 0.1, 0.1])),
        "right": rectangle([("translate", ([1, 1, 1],)), ("rotate", ([0, 1, 0], -90)), ("scale", ([2, 1, 1],))],
                           diffuse([0.1, 0.6, 0.1])),
        "sphere": {"type": "sphere", "center": [0, 0.45, 0], "radius": 0.45, "bsdf": diffuse([0.7, 0.7, 0.7])},
    }


def transform(ops):
    """A ScalarTransform4f from [(op, args)], applied right to left as written (T1 @ T2 @ ...)."""
    t = mi.ScalarTransform4f()
    for op, args in ops:
        t = getattr(t, op)(*args)
    return t


def scene_dict(name, spp, res, pbrt_maxdepth):
    """The Mitsuba version of scene `name` (a key of SCENES)."""
    origin, target, fov = SCENES[name]["camera"]

    def diffuse(rgb):
        return {"type": "diffuse", "reflectance": {"type": "rgb", "value": rgb}}

    return {
        "type": "scene",
        # rr_depth 4: roulette once 4 bounces are done, as the file's pbrt-v3 rule.
        "integrator": {"type": "path", "max_depth": pbrt_maxdepth + 1, "rr_depth": 4},
        "sensor": {
            "type": "perspective",
            "fov": fov,
            "fov_axis": "smaller",
            "to_world": mi.ScalarTransform4f().look_at(origin=origin, target=target, up=[0, 1, 0]),
            "sampler": {"type": "independent", "sample_count": spp},
            "film": {
                "type": "hdrfilm",
                "width": res,
                "height": res,
                "pixel_format": "rgb",
                "rfilter": {"type": "box"},
            },
        },
        **SCENES[name]["shapes"](diffuse),
    }


def run_nyquist(exe, scene, out, spp, res, threads, extra=()):
    """One nyquist render: (render seconds from its summary, whole-process seconds)."""
    cmd = [exe, "render", scene, "-o", out, "--spp", str(spp), "--resolution", f"{res}x{res}", *extra]
    if threads:
        cmd += ["--threads", str(threads)]
    t = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t
    if p.returncode != 0:
        sys.exit(f"nyquist failed:\n{p.stderr}")
    m = re.search(r"^([0-9.]+) s on (\d+) thread", p.stderr, re.M)
    if not m:
        sys.exit(f"no render time in nyquist's summary:\n{p.stderr}")
    return float(m.group(1)), wall


def ratio(x, base):
    """`x / base` as the table prints it; "-" where the base rounds to 0 s (nyquist's summary gives
    hundredths: a CI-sized render can take less than 5 ms)."""
    return f"{x / base:.2f}" if base > 0 else "-"


def spread(v):
    return f"{statistics.median(v):.3f} ({min(v):.3f}-{max(v):.3f})"


def llvm_backend(width):
    """Dr.Jit's LLVM target as (cpu, vector width); with `width`, first narrows it to that many
    lanes (AVX-512 turned off at 8 or fewer), so that hosts with different vector units can be
    compared at the same width. Dr.Jit exports these functions from libdrjit-core.so under C++
    names (jit.h: jit_llvm_set_target, jit_llvm_target_cpu, jit_llvm_vector_width)."""
    import ctypes
    import drjit as dr

    lib = ctypes.CDLL(os.path.join(dr.__path__[0], "libdrjit-core.so"))

    def fn(plain, mangled):
        for n in (plain, mangled):
            try:
                return getattr(lib, n)
            except AttributeError:
                pass
        sys.exit(f"--llvm-width: this Dr.Jit exports no {plain}")

    cpu = fn("jit_llvm_target_cpu", "_Z19jit_llvm_target_cpuv")
    cpu.restype = ctypes.c_char_p
    vw = fn("jit_llvm_vector_width", "_Z21jit_llvm_vector_widthv")
    vw.restype = ctypes.c_uint32
    if width:
        features = fn("jit_llvm_target_features", "_Z24jit_llvm_target_featuresv")
        features.restype = ctypes.c_char_p
        feats = (features() or b"").decode()
        if width <= 8:
            feats = ",".join(f if not f.startswith("+avx512") else "-" + f[1:] for f in feats.split(",") if f)
        set_target = fn("jit_llvm_set_target", "_Z19jit_llvm_set_targetPKcS0_j")
        set_target.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_uint32]
        set_target(cpu(), feats.encode(), width)
    return cpu().decode(), vw()


def compare(name, a, variants, threads):
    """Renders scene `name` a.runs times with each renderer; prints its tables; True if the
    images agree."""
    import drjit as dr

    scene_file = SCENES[name]["file"]
    spp = a.spp or SCENES[name]["spp"]
    # The files say maxdepth 5; another depth is set on nyquist's command line.
    depth = [] if a.maxdepth == 5 else ["--set", f"integrator.maxdepth={a.maxdepth}"]
    scenes = {}
    llvm_note = ""
    for v in list(variants):
        try:
            mi.set_variant(v)
            if v.startswith("llvm"):
                dr.set_thread_count(threads)
                cpu, width = llvm_backend(a.llvm_width)
                print(f"{name}: {v} compiles for {cpu}, {width} lanes", file=sys.stderr)
                llvm_note = f"; {v}: {cpu}, {width} lanes"
            scenes[v] = mi.load_dict(scene_dict(name, spp, a.resolution, a.maxdepth))
            print(f"{name}: warming up {v} ...", file=sys.stderr)
            mi.render(scenes[v], spp=spp)
        except Exception as e:  # e.g. llvm_ad_rgb without a usable libLLVM
            print(f"note: Mitsuba variant {v} cannot render here ({e}); skipped", file=sys.stderr)
            variants.remove(v)
            scenes.pop(v, None)

    tmp = tempfile.mkdtemp(prefix="mitsuba-compare-")
    ny_out = os.path.join(tmp, "nyquist.exr")
    ny3_out = os.path.join(tmp, "nyquist-v3.exr")
    v3 = "nyquist, pbrt-v3's estimator"
    pgo = "nyquist, PGO build"
    pgo_out = os.path.join(tmp, "nyquist-pgo.exr")
    times = {"nyquist": [], "nyquist (whole process)": [], v3: []}
    if a.nyquist_pgo:
        times[pgo] = []
    images = {}
    for v in variants:
        times[f"mitsuba {v}"] = []
    # nyquist warms up too: its first render after Mitsuba's warm-ups was always slow (by 40 %).
    print(f"{name}: warming up nyquist ...", file=sys.stderr)
    run_nyquist(a.nyquist, scene_file, ny_out, spp, a.resolution, a.threads, depth)
    if a.nyquist_pgo:
        run_nyquist(a.nyquist_pgo, scene_file, pgo_out, spp, a.resolution, a.threads, depth)
    for run in range(a.runs):
        order = ["nyquist"] + ([pgo] if a.nyquist_pgo else []) + variants + [v3]
        if run % 2 == 1:
            order.reverse()
        for who in order:
            if who == "nyquist":
                r, w = run_nyquist(a.nyquist, scene_file, ny_out, spp, a.resolution, a.threads, depth)
                times["nyquist"].append(r)
                times["nyquist (whole process)"].append(w)
            elif who == pgo:
                r, _ = run_nyquist(a.nyquist_pgo, scene_file, pgo_out, spp, a.resolution, a.threads, depth)
                times[pgo].append(r)
            elif who == v3:
                r, _ = run_nyquist(a.nyquist, scene_file, ny3_out, spp, a.resolution, a.threads,
                                   depth + ["--set", "integrator.mis=pbrt-v3",
                                            "--set", "integrator.lightsamplestrategy=spatial"])
                times[v3].append(r)
            else:
                mi.set_variant(who)
                t = time.perf_counter()
                img = mi.render(scenes[who], spp=spp, seed=run)
                img = np.array(img)  # waits for the render to finish
                times[f"mitsuba {who}"].append(time.perf_counter() - t)
                images[f"mitsuba {who}"] = img
        print(f"{name}: run {run + 1}/{a.runs} done", file=sys.stderr)

    mi.set_variant(variants[0] if variants else "scalar_rgb")
    ny = np.array(mi.Bitmap(ny_out))[:, :, :3].astype(np.float64)
    images[v3] = np.array(mi.Bitmap(ny3_out))
    print(f"\n{scene_file}: {a.resolution}x{a.resolution}, {spp} spp, independent sampler, "
          f"path depth {a.maxdepth}, box filter, {threads} thread(s); Mitsuba {mi.__version__}{llvm_note}; {a.runs} run(s)\n")
    # A busy host only ever slows a run down, so the fastest runs' ratio is
    # the one its noise disturbs least; the medians' is printed beside it.
    print("| renderer | render s, median (min-max) | ratio to nyquist (median) | ratio to nyquist (fastest runs) |")
    print("|---|---:|---:|---:|")
    base = statistics.median(times["nyquist"])
    fastest = min(times["nyquist"])
    for who, v in times.items():
        print(f"| {who} | {spread(v)} | {ratio(statistics.median(v), base)} | {ratio(min(v), fastest)} |")
    print("\n| image | mean R | mean G | mean B | mean (grey) | difference to nyquist |")
    print("|---|---:|---:|---:|---:|---:|")
    ny_mean = ny.mean()
    print(f"| nyquist | {ny[..., 0].mean():.5f} | {ny[..., 1].mean():.5f} | {ny[..., 2].mean():.5f} | {ny_mean:.5f} | |")
    ok = True
    for who, img in images.items():
        img = img[:, :, :3].astype(np.float64)
        m = img.mean()
        # A black image (no light seen directly at --maxdepth 0) agrees only with black.
        d = m / ny_mean - 1.0 if ny_mean > 0 else (0.0 if m == 0 else float("inf"))
        ok &= abs(d) <= a.tolerance
        print(f"| {who} | {img[..., 0].mean():.5f} | {img[..., 1].mean():.5f} | {img[..., 2].mean():.5f} | {m:.5f} | {d * 100:+.2f} % |")
    if a.nyquist_pgo:
        with open(ny_out, "rb") as f1, open(pgo_out, "rb") as f2:
            same = f1.read() == f2.read()
        ok &= same
        print(f"\nthe PGO build's image is byte-identical to the other build's: {'yes' if same else 'NO'}")
    print(f"\nimages agree (means within {a.tolerance * 100:.1f} %): {'yes' if ok else 'NO'}")
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nyquist", required=True, help="the nyquist binary")
    ap.add_argument("--nyquist-pgo", help="a second nyquist binary (tools/pgo-build), timed alongside; "
                    "its images must be byte-identical to the first's")
    ap.add_argument("--scenes", default=",".join(SCENES), help=f"comma-separated, of: {', '.join(SCENES)}")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--spp", type=int, default=0, help="samples per pixel (default: the scene's, 64 for the open scenes, 16 for closed-box)")
    ap.add_argument("--resolution", type=int, default=512)
    ap.add_argument("--maxdepth", type=int, default=5,
                    help="pbrt's maxdepth (bounces; Mitsuba's max_depth is one more): 0 times camera rays "
                    "and their hits alone, 1 adds the first bounce's direct light, so that runs at 0, 1 "
                    "and 5 split the render time into stages")
    ap.add_argument("--threads", type=int, default=0, help="threads for all renderers (default: all cores)")
    ap.add_argument("--variants", default="scalar_rgb,llvm_ad_rgb")
    ap.add_argument("--llvm-width", type=int, default=0,
                    help="Dr.Jit's LLVM vector width (4, 8 or 16; AVX-512 off at 8 or fewer), to compare "
                    "hosts with different vector units at one width (default: the host's own)")
    ap.add_argument("--tolerance", type=float, default=0.01, help="largest relative difference of the means")
    a = ap.parse_args()
    if a.maxdepth < 0:
        sys.exit("--maxdepth: must be at least 0")
    names = [n for n in a.scenes.split(",") if n]
    for n in names:
        if n not in SCENES:
            sys.exit(f"--scenes: unknown scene {n!r} (known: {', '.join(SCENES)})")

    variants = [v for v in a.variants.split(",") if v]
    available = mi.variants()
    for v in list(variants):
        if v not in available:
            print(f"note: Mitsuba variant {v} is not available here; skipped", file=sys.stderr)
            variants.remove(v)
    threads = a.threads or os.cpu_count()
    if a.threads and "scalar_rgb" in variants:
        print("note: Mitsuba's scalar variants use all cores whatever --threads says", file=sys.stderr)
    ok = True
    for n in names:
        ok &= compare(n, a, list(variants), threads)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
