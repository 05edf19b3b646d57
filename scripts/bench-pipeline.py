#!/usr/bin/env python3
"""End-to-end bake figures for docs/benchmarks.md: per shared mesh, bake time by stage,
segments in range (front light -> solved light -> + offsets), both depth metrics, output
sizes against the OBJ, and decode (inspect) time. Prints a Markdown table.

    python3 scripts/bench-pipeline.py [BINARY] [--size 1024x1024] [--subdivided-spot]
"""
import json, os, subprocess, sys, tempfile, time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
args = [a for a in sys.argv[1:] if not a.startswith("--")]
binary = args[0] if args else os.path.join(root, "build", "tools", "stereotoon")
size = "1024x1024"
if "--size" in sys.argv:
    size = sys.argv[sys.argv.index("--size") + 1]
meshes_dir = os.environ.get("STEREOTOON_SHARED_MESHES",
                            os.path.join(root, "..", "shared", "assets", "meshes"))
meshes = ["spot.obj", "homer.obj", "knot1.obj", "fandisk.obj", "kuka-kr16-robot.obj",
          "stanford-bunny.obj", "steins-asteroid.obj", "stanford-dragon-res2.obj"]
rows = []
with tempfile.TemporaryDirectory() as tmp:
    jobs = [(m, []) for m in meshes]
    if "--subdivided-spot" in sys.argv:
        jobs.append(("spot.obj", ["--subdivide", "2"]))
    for m, extra in jobs:
        src = os.path.join(meshes_dir, m)
        glb, drc, rep = (os.path.join(tmp, "o" + e) for e in (".glb", ".drc", ".json"))
        t0 = time.time()
        subprocess.run([binary, "bake", src, "-o", glb, "--drc", drc, "--report", rep,
                        "--size", size, "-q"] + extra, check=True)
        wall = time.time() - t0
        t1 = time.time()
        subprocess.run([binary, "inspect", glb, "--json"], check=True, stdout=subprocess.DEVNULL)
        decode = time.time() - t1
        r = json.load(open(rep))["inputs"][0]
        k = r["keyframes"][0]
        t = r["timings_s"]
        obj = os.path.getsize(src)
        rows.append((m + (" " + " ".join(extra) if extra else ""), r["mesh"]["processed_triangles"],
                     len(k["segments"]), k["in_range_initial"], k["in_range"], k["in_range_offsets"],
                     k["depth_mse_harmonic_initial"], k["depth_mse_harmonic"],
                     k["depth_mse_harmonic_offsets"], t, wall, os.path.getsize(glb) / obj,
                     os.path.getsize(drc) / obj, decode))
print(f"Size {size}, default front keyframe, ceres solver.\n")
print("| mesh | triangles | segments | in range: front → light → +offsets | harmonic depth MSE ×1e-3: front / light / +offsets | curvature s | G-buffer s | light s | offsets s | depth s | lines s | encode s | bake wall s | .glb / OBJ | .drc / OBJ | inspect (decode) s |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for (m, tri, segs, a, b, c, d0, d1, d2, t, wall, g, dr, dec) in rows:
    print(f"| {m} | {tri} | {segs} | {a:.2f} → {b:.2f} → {c:.2f} | {d0*1e3:.2f} / {d1*1e3:.2f} / {d2*1e3:.2f} "
          f"| {t['curvature']:.3f} | {t['gbuffer']:.3f} | {t['light']:.3f} | {t['offsets']:.3f} | {t['depth']:.3f} "
          f"| {t['lines']:.3f} | {t['encode']:.3f} | {wall:.2f} | {g:.0%} | {dr:.0%} | {dec:.2f} |")
