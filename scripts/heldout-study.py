#!/usr/bin/env python3
"""Held-out check of the depth objective (issue 23; docs/depth.md "The front light as a
bound"): default bakes of meshes the objective was never tuned on — four assimp-testmodels
meshes (Wuson, spider, regr01, 2CylinderEngine), a bumped torus and a bumpy sphere written by
scripts/study_meshes.py — each from the default view and two seeded random views, and the 8
shared meshes from two seeded random views each; prints per keyframe and in summary the default bake against the
front light (the report's `*_initial`: the initial light without offsets) on the stereo
matcher (without and with lines), the harmonic model and the in-range share.

  scripts/heldout-study.py BINARY SHARED_DIR OUT_DIR [--size 512] [--extra "--objective-front-bound off"]

Reports are kept in OUT_DIR; a report already there is not baked again (rerun into a new
folder for a new binary). Needs the Debian package assimp-testmodels (scripts/install-deps.sh).
"""
import argparse, json, math, os, random, statistics, subprocess, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study_meshes import write_bumpy, write_torus  # noqa: E402 (the generated meshes, one writer)

ASSIMP = "/usr/share/assimp/models"
REAL = ["OBJ/WusonOBJ.obj", "OBJ/spider.obj", "OBJ/regr01.obj",
        "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"]
SHARED = ["spot", "fandisk", "homer", "knot1", "kuka-kr16-robot", "stanford-bunny",
          "stanford-dragon-res2", "steins-asteroid"]


def random_views(binary, mesh, path, seed, n=2):
    """n keyframes at seeded random azimuths and elevations (-25..55 degrees), the bounding
    sphere filling the 40-degree field of view."""
    info = json.loads(subprocess.run([binary, "inspect", mesh, "--json", "-q"], capture_output=True, text=True,
                                     check=True).stdout)
    lo, hi = info["bbox"]
    c = [(a + b) / 2 for a, b in zip(lo, hi)]
    d = 0.5 * math.dist(lo, hi) / math.sin(math.radians(20))
    rnd = random.Random(seed)
    kfs = []
    for k in range(n):
        az, el = rnd.uniform(0, 2 * math.pi), math.radians(rnd.uniform(-25, 55))
        eye = [c[0] + d * math.cos(el) * math.sin(az), c[1] + d * math.sin(el), c[2] + d * math.cos(el) * math.cos(az)]
        kfs.append({"time": float(k), "eye": eye, "target": c, "up": [0, 1, 0], "fov_y_deg": 40})
    with open(path, "w") as f:
        json.dump({"keyframes": kfs}, f)


def keyframes(report):
    with open(report) as f:
        for inp in json.load(f)["inputs"]:
            yield from inp.get("keyframes", [])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("shared")
    ap.add_argument("out")
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--extra", default="", help="bake options added to every run")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    write_torus(os.path.join(a.out, "torus.obj"))
    write_bumpy(os.path.join(a.out, "bumpy.obj"))
    real = [os.path.join(ASSIMP, m) for m in REAL] + [os.path.join(a.out, m) for m in ("torus.obj", "bumpy.obj")]
    jobs = [(m, os.path.splitext(os.path.basename(m))[0], False) for m in real]
    jobs += [(m, os.path.splitext(os.path.basename(m))[0] + "-rnd", True) for m in real if not m.endswith(".glb")]
    jobs += [(os.path.join(a.shared, "assets", "meshes", s + ".obj"), s + "-rnd", True) for s in SHARED]
    rows = []
    for mesh, name, rnd in jobs:
        rep = os.path.join(a.out, name + ".json")
        if not os.path.exists(rep):
            cmd = [a.binary, "bake", mesh, "-o", os.path.join(a.out, name + ".glb"), "--size",
                   "%dx%d" % (a.size, a.size), "--report", rep, "-q"] + a.extra.split()
            if rnd:
                views = os.path.join(a.out, name + ".views.json")
                random_views(a.binary, mesh, views, sum(map(ord, name)))
                cmd += ["--views", views]
            subprocess.run(cmd, check=True)
        for i, k in enumerate(keyframes(rep)):
            ch = lambda key: 100 * (k[key + "_offsets"] / k[key + "_initial"] - 1)  # noqa: E731
            rows.append(dict(name="%s k%d" % (name, i), chosen=k["objective_chosen"], m=ch("depth_matcher"),
                             l=ch("depth_matcher_lines"), h=ch("depth_mse_harmonic"),
                             r=k["in_range_offsets"] - k["in_range_initial"]))
    print("| keyframe | chosen | matcher | matcher + lines | harmonic | in-range change |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print("| %s | %s | %+.1f %% | %+.1f %% | %+.1f %% | %+.2f |" % (r["name"], r["chosen"], r["m"], r["l"], r["h"], r["r"]))
    med = lambda k: statistics.median(r[k] for r in rows)  # noqa: E731
    worse = lambda k, t: ", ".join("%s %+.1f %%" % (r["name"], r[k]) for r in rows if r[k] > t) or "none"  # noqa: E731
    print()
    print("%d keyframes at %d²: matcher median %+.1f %% (worse by > 2 %%: %s); with lines %+.1f %% (%s); "
          "harmonic %+.1f %% (worse by > 3 %%: %s); in-range change min %+.2f; baked as the front light: %d" % (
              len(rows), a.size, med("m"), worse("m", 2), med("l"), worse("l", 2), med("h"), worse("h", 3),
              min(r["r"] for r in rows), sum(r["chosen"] == "initial_a0" for r in rows)))


if __name__ == "__main__":
    sys.exit(main())
