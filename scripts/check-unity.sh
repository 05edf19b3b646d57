#!/usr/bin/env bash
# CI check of the unity configuration (STEREOTOON_UNITY_BUILD, which README command 1 and
# scripts/first-use.sh build): every batch that CMake makes of the stereotoon target's sources
# is compiled by the compiler's front end only (-fsyntax-only -Werror, the build's own flags),
# so that a clash of file-local names between two files of one batch (two static functions,
# constants or anonymous-namespace types of one name) or a warning that only a batch shows
# (-Wsubobject-linkage, -Wclass-memaccess: session 8) fails here instead of on a user's first
# build. No objects, no link: 25 batches, 177 s CPU (the unity build: 300 s), 4 min 23 s wall
# niced at load 6-9 on 2 cores (session 9; docs/benchmarks.md "First use"). Configures ${UNITY_CHECK_DIR:-build-unity-check} (tests and benchmarks off);
# JOBS compiles at once (default: the core count). Exit 1 naming the batches that fail.
set -euo pipefail
cd "$(dirname "$0")/.."
DIR=${UNITY_CHECK_DIR:-build-unity-check}
JOBS=${JOBS:-$(nproc)}
cmake -S . -B "$DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSTEREOTOON_UNITY_BUILD=ON \
  -DSTEREOTOON_BUILD_TESTS=OFF -DSTEREOTOON_BUILD_BENCHMARKS=OFF \
  -DCMAKE_C_COMPILER_LAUNCHER= -DCMAKE_CXX_COMPILER_LAUNCHER= >/dev/null
python3 - "$DIR/compile_commands.json" "$JOBS" <<'PY'
import json, shlex, subprocess, sys
from concurrent.futures import ThreadPoolExecutor

entries = [e for e in json.load(open(sys.argv[1])) if "/Unity/unity_" in e["file"]]
if not entries:
    sys.exit("check-unity: no unity batches in %s (is STEREOTOON_UNITY_BUILD on?)" % sys.argv[1])


def check(e):
    args = shlex.split(e["command"]) if "command" in e else list(e["arguments"])
    out = []
    skip = False
    for a in args:  # drop "-o <object>": nothing is written
        if skip:
            skip = False
        elif a == "-o":
            skip = True
        else:
            out.append(a)
    r = subprocess.run(out + ["-fsyntax-only", "-Werror"], cwd=e["directory"],
                       capture_output=True, text=True)
    return e["file"], r.returncode, r.stderr


failed = []
with ThreadPoolExecutor(max_workers=max(1, int(sys.argv[2]))) as pool:
    for f, rc, err in pool.map(check, entries):
        if rc != 0:
            failed.append(f)
            sys.stderr.write(err)
if failed:
    sys.stderr.write("check-unity: %d of %d unity batches fail (a file-local name used by two "
                     "files of one batch, or a warning inside a batch): %s\nRename the clashing "
                     "name, or exclude the file in CMakeLists.txt (SKIP_UNITY_BUILD_INCLUSION) "
                     "saying why.\n" % (len(failed), len(entries), ", ".join(failed)))
    sys.exit(1)
print("check-unity: %d unity batches compile cleanly (-fsyntax-only -Werror)" % len(entries))
PY
