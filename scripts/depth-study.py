#!/usr/bin/env python3
"""Issue 23 study (docs/depth.md "Study"): bakes every shared mesh with the default views and
with ../shared/oracle/views/<mesh>.json, as `--objective ratio --solver thesis`, `--objective
ratio --solver ceres` and the default bake (`--objective depth`), and prints, per mesh and view
set, the three depth models (stereo matcher RMS px, harmonic and nearest-feature MSE x1e-3) and
the in-range share for the front light (the start), each solver's light with its offsets, and
the default bake vs front light, from the bake reports alone. The row "matcher+lines px" is the
same matcher with the baked lines drawn into both eyes (`depth_matcher_lines*`, docs/depth.md
"With lines"; the front light with its own lines; reports without those fields print "—"). The
summary lists the keyframes whose rule started without offsets ("No offsets as a choice").

  scripts/depth-study.py BINARY SHARED_DIR [--size 512] [--meshes spot,knot1] [--out DIR]
                        [--depth-only] [--extra "--objective-line-features on"]

--depth-only bakes the default (depth) run alone; the thesis and ceres columns print "—".
--extra adds bake options to every run (e.g. the depth objective's switches, docs/cli.md).
"""
import argparse, json, os, statistics, subprocess, sys, tempfile

MESHES = ["spot", "fandisk", "homer", "knot1", "kuka-kr16-robot", "stanford-bunny",
          "stanford-dragon-res2", "steins-asteroid"]
STEP_PX = 1.0 / 16  # the matcher's sub-pixel step (OpenCV SGBM)
RUNS = [("thesis", ["--objective", "ratio", "--solver", "thesis"]),
        ("ceres", ["--objective", "ratio", "--solver", "ceres"]),
        ("depth", ["--objective", "depth"])]


def bake(binary, mesh, views, size, extra, out):
    report = out + ".json"
    cmd = [binary, "bake", mesh, "-o", out + ".glb", "--size", f"{size}x{size}",
           "--report", report, "-q"] + extra
    if views:
        cmd += ["--views", views]
    subprocess.run(cmd, check=True)
    with open(report) as f:
        return json.load(f)["inputs"][0]["keyframes"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("shared")
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--meshes", default=",".join(MESHES))
    ap.add_argument("--out", default=None)
    ap.add_argument("--depth-only", action="store_true")
    ap.add_argument("--extra", default="", help="bake options added to every run")
    a = ap.parse_args()
    out = a.out or tempfile.mkdtemp(prefix="depth-study-")
    rows, change = [], {v: {"m": [], "h": [], "r": [], "worse": [], "l": [], "lworse": [],
                            "plain": []} for v in ("default", "oracle")}
    runs = [r for r in RUNS if r[0] == "depth"] if a.depth_only else RUNS
    print("| views | mesh | model | front | thesis+o | ceres+o | depth+o | depth+o vs front |")
    print("|---|---|---|---|---|---|---|---|")
    for name in a.meshes.split(","):
        mesh = os.path.join(a.shared, "assets", "meshes", name + ".obj")
        for vs in ("default", "oracle"):
            views = None
            if vs == "oracle":
                oracle = os.path.join(a.shared, "oracle", "views", name + ".json")
                if not os.path.exists(oracle):
                    continue
                with open(oracle) as f:
                    ov = json.load(f)  # {center, radius, eye}: one keyframe, front light at the eye
                views = os.path.join(out, name + "_oracle_views.json")
                with open(views, "w") as f:
                    json.dump({"keyframes": [{"eye": ov["eye"], "target": ov["center"]}]}, f)
            res = {r: bake(a.binary, mesh, views, a.size, extra + a.extra.split(),
                           os.path.join(out, f"{name}_{vs}_{r}"))[0]
                   for r, extra in runs}
            d = res["depth"]
            # The rule's start without offsets (docs/depth.md "No offsets as a choice").
            none = d.get("objective_acceptance", {}).get("offsets_against_none", {})
            if none.get("start") == "initial_a0":
                change[vs]["plain"].append("%s (%s, a %g)" % (name, d.get("objective_chosen"),
                                                             d.get("aggressiveness", -1)))
            cells = {
                "matcher px": ("depth_matcher_initial", "depth_matcher_offsets", "%.3f", 1),
                "matcher+lines px": ("depth_matcher_lines_initial", "depth_matcher_lines_offsets", "%.3f", 1),
                "harmonic x1e-3": ("depth_mse_harmonic_initial", "depth_mse_harmonic_offsets", "%.2f", 1e3),
                "nearest x1e-3": ("depth_mse_initial", "depth_mse_offsets", "%.2f", 1e3),
                "in range": ("in_range_initial", "in_range_offsets", "%.2f", 1),
            }
            for model, (front_key, key, fmt, scale) in cells.items():
                if front_key not in d:
                    print("| %s | %s | %s | — | — | — | — | — |" % (vs, name, model))
                    continue
                front = d[front_key]
                vals = [res[r][key] if r in res else float("nan") for r in ("thesis", "ceres", "depth")]
                if model == "in range":
                    rel = "%+.2f" % (vals[2] - front)
                    change[vs]["r"].append(vals[2] - front)
                else:
                    rel = "%+.0f%%" % (100 * (vals[2] / front - 1)) if front > 0 else "—"
                    # Worse by > 2 % (the target), with the loss in px: below the
                    # matcher's 1/16-px step it is marked "(< step)" (docs/depth.md, session 9).
                    worse = "%s %+.0f%% (%+.3f px%s)" % (
                        name, 100 * (vals[2] / front - 1), vals[2] - front,
                        ", < step" if vals[2] - front <= STEP_PX else "")
                    if model == "matcher px":
                        change[vs]["m"].append(vals[2] / front - 1)
                        if vals[2] / front - 1 > 0.02:
                            change[vs]["worse"].append(worse)
                    if model == "matcher+lines px":
                        change[vs]["l"].append(vals[2] / front - 1)
                        if vals[2] / front - 1 > 0.02:
                            change[vs]["lworse"].append(worse)
                    if model.startswith("harmonic"):
                        change[vs]["h"].append(vals[2] / front - 1)
                print("| %s | %s | %s | %s | %s | %s |" % (
                    vs, name, model, fmt % (front * scale),
                    " | ".join("—" if v != v else fmt % (v * scale) for v in vals), rel))
            sys.stdout.flush()
    for vs, c in change.items():
        if c["m"]:
            worst = max(c["m"])
            print(f"\n{vs} views: matcher depth+o vs front median {100*statistics.median(c['m']):+.0f}%, "
                  f"worst {100*worst:+.0f}%; harmonic median {100*statistics.median(c['h']):+.0f}%; "
                  f"in range change min {min(c['r']):+.2f}; matcher worse by > 2%: "
                  f"{', '.join(c['worse']) or 'none'} (n={len(c['m'])}, size {a.size})")
        if c["l"]:
            print(f"{vs} views: matcher+lines depth+o vs front median "
                  f"{100*statistics.median(c['l']):+.0f}%, worst {100*max(c['l']):+.0f}%; worse by > 2%: "
                  f"{', '.join(c['lworse']) or 'none'}")
        if c["m"]:
            print(f"{vs} views: start without offsets (the offsets made the matcher worse): "
                  f"{', '.join(c['plain']) or 'none'}")


if __name__ == "__main__":
    main()
