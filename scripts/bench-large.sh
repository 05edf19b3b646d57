#!/usr/bin/env bash
# Large-mesh bake (issue 11; docs/benchmarks.md "Large meshes"): Loop-subdivides a shared
# mesh into a temporary OBJ of millions of triangles, bakes it with --report, and prints the
# peak memory (GNU time's maximum resident set size), wall and CPU time, and the report's
# per-stage timings.
#   scripts/bench-large.sh [MESH [STEPS [BAKE OPTIONS...]]]
#     default: homer.obj 4 (12,000 x 4^4 = 3,072,000 triangles)
# Needs a Release build (${BUILD_DIR:-build}/tools/stereotoon), /usr/bin/time and python3.
# Writes only under a temporary folder (removed at the end unless KEEP=1).
set -euo pipefail
cd "$(dirname "$0")/.."
MESHES=${STEREOTOON_SHARED_MESHES:-../shared/assets/meshes}
MESH=${1:-homer.obj}
STEPS=${2:-4}
shift $(( $# > 2 ? 2 : $# )) || true
BIN=${STEREOTOON:-${BUILD_DIR:-build}/tools/stereotoon}
[ -x "$BIN" ] || { echo "bench-large: no binary at $BIN (build first or set STEREOTOON)"; exit 1; }
[ -x /usr/bin/time ] || { echo "bench-large: needs /usr/bin/time (apt-get install time)"; exit 1; }
TMP=$(mktemp -d "${TMPDIR:-/tmp}/stereotoon-large.XXXXXX")
[ "${KEEP:-0}" = 1 ] || trap 'rm -rf "$TMP"' EXIT
stem=$(basename "$MESH" .obj)
big="$TMP/${stem}_loop${STEPS}.obj"

# Loop subdivision (C. Loop 1987; the rules of lib/mesh/subdivide_loop.h: interior vertices
# with Loop's beta, interior edges 3/8-1/8, boundary as a cubic B-spline) in plain Python:
# slow (about a minute per million output triangles) but with no dependency and independent
# of the code under test.
python3 - "$MESHES/$MESH" "$STEPS" "$big" <<'PY'
import math, sys
src, steps, dst = sys.argv[1], int(sys.argv[2]), sys.argv[3]
V, F = [], []
with open(src) as f:
    for line in f:
        if line.startswith("v "):
            V.append(tuple(float(x) for x in line.split()[1:4]))
        elif line.startswith("f "):
            idx = [int(w.split("/")[0]) - 1 for w in line.split()[1:]]
            for k in range(1, len(idx) - 1):
                F.append((idx[0], idx[k], idx[k + 1]))
for _ in range(steps):
    edge = {}      # (a, b) a < b -> new vertex index
    opp = {}       # (a, b) -> list of opposite vertices
    nbr = [set() for _ in V]
    for (a, b, c) in F:
        for (p, q, r) in ((a, b, c), (b, c, a), (c, a, b)):
            k = (p, q) if p < q else (q, p)
            opp.setdefault(k, []).append(r)
            nbr[p].add(q); nbr[q].add(p)
    boundary = [[] for _ in V]
    for (p, q), o in opp.items():
        if len(o) == 1:
            boundary[p].append(q); boundary[q].append(p)
    NV = []
    for i, v in enumerate(V):
        n = len(nbr[i])
        if boundary[i]:
            if len(boundary[i]) == 2:
                b0, b1 = V[boundary[i][0]], V[boundary[i][1]]
                NV.append(tuple(0.75 * v[d] + 0.125 * (b0[d] + b1[d]) for d in range(3)))
            else:
                NV.append(v)
        elif n == 0:
            NV.append(v)
        else:
            beta = (0.625 - (0.375 + math.cos(2 * math.pi / n) / 4) ** 2) / n
            s = [0.0, 0.0, 0.0]
            for j in nbr[i]:
                for d in range(3):
                    s[d] += V[j][d]
            NV.append(tuple((1 - n * beta) * v[d] + beta * s[d] for d in range(3)))
    def mid(p, q):
        k = (p, q) if p < q else (q, p)
        e = edge.get(k)
        if e is None:
            o = opp[k]
            a, b = V[k[0]], V[k[1]]
            if len(o) == 2:
                c, d2 = V[o[0]], V[o[1]]
                pt = tuple(0.375 * (a[d] + b[d]) + 0.125 * (c[d] + d2[d]) for d in range(3))
            else:
                pt = tuple(0.5 * (a[d] + b[d]) for d in range(3))
            e = len(NV)
            NV.append(pt)
            edge[k] = e
        return e
    NF = []
    for (a, b, c) in F:
        ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
        NF += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
    V, F = NV, NF
with open(dst, "w") as f:
    f.write("# %s, %d Loop steps (scripts/bench-large.sh)\n" % (src.split("/")[-1], steps))
    f.write("".join("v %.9g %.9g %.9g\n" % v for v in V))
    f.write("".join("f %d %d %d\n" % (a + 1, b + 1, c + 1) for (a, b, c) in F))
print("bench-large: %s: %d vertices, %d triangles" % (dst, len(V), len(F)))
PY

echo "bench-large: load average before the bake: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/time -v "$BIN" bake "$big" -o "$TMP/out.glb" --report "$TMP/report.json" "$@" \
  2> "$TMP/time.txt" || { cat "$TMP/time.txt"; exit 1; }
grep -E "Maximum resident|Elapsed|User time|System time|Percent of CPU" "$TMP/time.txt"
python3 - "$TMP/report.json" "$TMP/out.glb" "$TMP/time.txt" <<'PY'
import json, os, re, sys
r = json.load(open(sys.argv[1]))
t = open(sys.argv[3]).read()
rss_kb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1))
def find(o, key):
    if isinstance(o, dict):
        if key in o: return o[key]
        for v in o.values():
            x = find(v, key)
            if x is not None: return x
    elif isinstance(o, list):
        for v in o:
            x = find(v, key)
            if x is not None: return x
    return None
tris = find(r, "triangles") or find(r, "triangle_count")
print("bench-large: output %.1f MB; peak RSS %.2f GiB" % (os.path.getsize(sys.argv[2]) / 1e6, rss_kb / 2**20))
if isinstance(tris, int) and tris > 0:
    print("bench-large: %d triangles, %.0f bytes of peak RSS per triangle" % (tris, rss_kb * 1024 / tris))
tm = find(r, "timings_s")
print("bench-large: report timings:", json.dumps(tm, indent=1) if tm is not None else "(none in report)")
PY
