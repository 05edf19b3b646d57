#!/usr/bin/env bash
# The Bazel rules end to end (issue 24; docs/pipeline.md "Bazel"):
#   remote_cache_test.sh STEREOTOON_BIN SOURCE_DIR
# 1. nginx with WebDAV PUT on a free 127.0.0.1 port is the shared HTTP cache (Bazel's protocol:
#    GET/PUT /ac/<hash> and /cas/<hash>); its config and root live in this test's temp dir.
# 2. "Machine A": a fresh copy of the example workspace (tests/bazel/example, plus knot1 and
#    homer from ../shared when present) with its own output base cooks every asset (N actions).
# 3. "Machine B": another fresh copy in another folder, another output base: the same targets
#    with 0 bake actions executed (all remote cache hits) and byte-identical outputs.
# 4. B changes one option of one asset, then one input mesh: each time exactly that asset is
#    re-cooked; A then picks B's new results from the cache without cooking.
# 5. Hermeticity: every bake ran in linux-sandbox (or processwrapper-sandbox where this machine
#    cannot run it; reported) with no network; under strace the tool opens nothing but its
#    declared inputs and outputs besides system files; a direct bake outside Bazel (other
#    folder, absolute paths, 2 threads) gives the same .glb bytes.
# Exit 77 (CTest SKIP) when bazel or nginx is missing, unless CI=true (then it fails).
# STEREOTOON_TEST_SPAWN_STRATEGY=processwrapper-sandbox forces the fallback sandbox.
set -euo pipefail
BIN=$(readlink -f "$1")
SRC=$(cd "$2" && pwd)
HERE=$(cd "$(dirname "$0")" && pwd)  # bazel_log.py, check_trace.py

need() {
  if ! command -v "$1" >/dev/null 2>&1; then
    if [ "${CI:-}" = "true" ]; then
      echo "FAIL: $1 is not installed (scripts/install-deps.sh installs it)"; exit 1
    fi
    echo "SKIP: $1 is not installed (scripts/install-deps.sh installs it)"; exit 77
  fi
}
need bazel
need nginx
need python3
NGINX=$(command -v nginx)

WORK=$(mktemp -d "${TMPDIR:-/tmp}/stereotoon-bazel.XXXXXX")
NGINX_PID=""
EXAMPLE=tests/bazel/example
cleanup() {
  local m
  for m in a b; do
    if [ -e "$WORK/ob_$m/server" ] && [ -d "$WORK/$m/$EXAMPLE" ]; then
      (cd "$WORK/$m/$EXAMPLE" && bazel --output_base="$WORK/ob_$m" shutdown >/dev/null 2>&1) || true
    fi
  done
  if [ -n "$NGINX_PID" ]; then kill "$NGINX_PID" 2>/dev/null || true; wait "$NGINX_PID" 2>/dev/null || true; fi
  chmod -R u+w "$WORK" 2>/dev/null || true
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
T0=$(date +%s)
step() { echo "== [$(( $(date +%s) - T0 )) s] $*"; }

# --- the cache server -------------------------------------------------------------------
mkdir -p "$WORK/nginx/root" "$WORK/nginx/tmp" "$WORK/nginx/logs"
USER_LINE=""
# As root nginx would hand the requests to "nobody", who cannot write into a private temp dir.
if [ "$(id -u)" -eq 0 ]; then USER_LINE="user root root;"; fi
start_nginx() {  # on a free port: picked, then bound by nginx (retried if taken meanwhile)
  PORT=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
  cat > "$WORK/nginx/nginx.conf" <<EOF
$USER_LINE
daemon off;
worker_processes 1;
pid $WORK/nginx/nginx.pid;
error_log $WORK/nginx/logs/error.log;
events { worker_connections 128; }
http {
  access_log $WORK/nginx/logs/access.log;
  client_body_temp_path $WORK/nginx/tmp;
  proxy_temp_path $WORK/nginx/tmp;
  fastcgi_temp_path $WORK/nginx/tmp;
  uwsgi_temp_path $WORK/nginx/tmp;
  scgi_temp_path $WORK/nginx/tmp;
  server {
    listen 127.0.0.1:$PORT;
    root $WORK/nginx/root;
    client_max_body_size 0;
    location / {
      dav_methods PUT;
      create_full_put_path on;
      dav_access user:rw;
    }
  }
}
EOF
  "$NGINX" -p "$WORK/nginx" -c "$WORK/nginx/nginx.conf" -e "$WORK/nginx/logs/error.log" \
    > "$WORK/nginx/logs/stdout.log" 2>&1 &
  NGINX_PID=$!
  for _ in $(seq 100); do
    if (exec 3<>"/dev/tcp/127.0.0.1/$PORT") 2>/dev/null; then return 0; fi
    if ! kill -0 "$NGINX_PID" 2>/dev/null; then NGINX_PID=""; return 1; fi
    sleep 0.1
  done
  return 1
}
for try in 1 2 3; do
  if start_nginx; then break; fi
  [ "$try" -lt 3 ] || { cat "$WORK/nginx/logs/"*; fail "nginx did not start"; }
done
step "nginx (WebDAV) on 127.0.0.1:$PORT"
CACHE=http://127.0.0.1:$PORT

# --- two checkouts ----------------------------------------------------------------------
# The example refers to ../../../bazel and ../../../assets: copy those with the same layout.
checkout() {
  local dst=$1
  mkdir -p "$dst/tests/bazel"
  cp -a "$SRC/bazel" "$SRC/assets" "$dst/"
  cp -a "$SRC/tests/bazel/example" "$dst/tests/bazel/"
  rm -f "$dst/tests/bazel/example"/bazel-*
  local shared="$SRC/../shared/assets/meshes"
  if [ -d "$shared" ]; then
    cp "$shared/knot1.obj" "$dst/tests/bazel/example/assets/models/"
  fi
}
checkout "$WORK/a"
checkout "$WORK/b"
N=$(ls "$WORK/a/$EXAMPLE/assets/models" | grep -c '\.obj$')
N=$((N + 1))  # + spot_keyframes
echo "assets: $N ($(ls "$WORK/a/$EXAMPLE/assets/models" | tr '\n' ' '))"

# One Bazel server per output base, reused for every build there, shut down at the end.
bz() {  # bz MACHINE LOGNAME bazel-args...
  local m=$1 log=$2
  shift 2
  (cd "$WORK/$m/$EXAMPLE" &&
    STEREOTOON_BIN="$BIN" bazel --output_base="$WORK/ob_$m" --max_idle_secs=120 "$@")
}

# Machine B starts its server and loads the workspace while A cooks (no bake: --nobuild), so
# that the two JVM start-ups overlap the cooking instead of adding to the wall time.
bz b warm build --nobuild //assets:all --color=no --curses=no > "$WORK/b_warm.log" 2>&1 &
WARM_PID=$!

step "probe linux-sandbox"
INSTALL_BASE=$(bz a probe info install_base 2>/dev/null)
STRATEGY=processwrapper-sandbox
if [ -n "${STEREOTOON_TEST_SPAWN_STRATEGY:-}" ]; then
  STRATEGY=$STEREOTOON_TEST_SPAWN_STRATEGY  # to try the fallback where linux-sandbox works
elif "$INSTALL_BASE/linux-sandbox" -N -- /bin/true >/dev/null 2>&1; then
  STRATEGY=linux-sandbox
else
  echo "NOTE: linux-sandbox cannot run here (needs user or mount namespaces); using" \
    "processwrapper-sandbox: still only declared inputs in the action's folder"
fi
echo "spawn strategy: $STRATEGY"

build() {  # build MACHINE NAME [extra args]: builds ${TARGET:-//assets:all}, exec log in $WORK/NAME.json
  local m=$1 name=$2
  shift 2
  if ! bz "$m" "$name" build "${TARGET:-//assets:all}" --remote_cache="$CACHE" --spawn_strategy="$STRATEGY" \
    --execution_log_json_file="$WORK/$name.json" --color=no --curses=no "$@" \
    > "$WORK/$name.log" 2>&1; then
    cat "$WORK/$name.log"
    fail "bazel build on machine $m ($name) failed"
  fi
  grep -E "processes|Elapsed" "$WORK/$name.log" | sed "s/^/  $name: /"
}

expect() {  # expect LOG EXECUTED HITS [TARGETS]
  read -r ex hi targets runners < <(python3 "$HERE/bazel_log.py" summary "$WORK/$1.json")
  echo "  $1: $ex bake actions executed ($targets; runner $runners), $hi remote cache hits"
  [ "$ex" -eq "$2" ] || fail "$1: $ex bake actions executed, expected $2"
  [ "$hi" -eq "$3" ] || fail "$1: $hi remote cache hits, expected $3"
  if [ -n "${4:-}" ]; then [ "$targets" = "$4" ] || fail "$1: cooked $targets, expected $4"; fi
  if [ "$ex" -gt 0 ] && [ "$runners" != "$STRATEGY" ]; then fail "$1: ran with $runners"; fi
}
outputs() {  # sha256 of every output file of //assets, by path
  (cd "$WORK/$1/$EXAMPLE/bazel-bin/assets" && find . -type f \( -name '*.glb' -o -name '*.drc' -o -name '*.json' \) \
    | LC_ALL=C sort | xargs sha256sum)
}

step "machine A: cold cook"
build a a1
expect a1 "$N" 0
outputs a > "$WORK/a1.sha"
[ "$(grep -c '\.glb$' "$WORK/a1.sha")" -eq "$N" ] || { cat "$WORK/a1.sha"; fail "not $N .glb outputs"; }
grep -q 'spot_keyframes.drc$' "$WORK/a1.sha" || fail "spot_keyframes.drc missing"
grep -q '"timings_s"' "$WORK/a/$EXAMPLE/bazel-bin/assets/models/spot.report.json" &&
  fail "the report carries wall-clock timings"
# No absolute path of the workspace, the output base or the tool in any output.
if grep -rlaF -e "$WORK" -e "$(dirname "$BIN")" "$WORK/a/$EXAMPLE/bazel-bin/assets/"; then
  fail "an output names an absolute path"
fi
HOST=$(hostname 2>/dev/null || cat /proc/sys/kernel/hostname)
if [ "${#HOST}" -ge 6 ] && grep -rlaF -e "$HOST" "$WORK/a/$EXAMPLE/bazel-bin/assets/"; then
  fail "an output names the host ($HOST)"
fi
ls "$WORK/nginx/root/ac" >/dev/null 2>&1 || fail "nothing was uploaded to the cache"

step "machine B: same targets from the shared cache"
wait "$WARM_PID" || { cat "$WORK/b_warm.log"; fail "machine B could not load the workspace"; }
build b b1
expect b1 0 "$N"
outputs b > "$WORK/b1.sha"
diff "$WORK/a1.sha" "$WORK/b1.sha" || fail "machine B's outputs differ from machine A's"

step "machine B: one option of one asset changes"
python3 - "$WORK/b/$EXAMPLE/assets/BUILD.bazel" <<'EOF'
import sys
p = sys.argv[1]
s = open(p).read()
old = 'views = "spot_views.json",\n    opts = ["--size", "256x256"],'
assert old in s, "spot_keyframes block not found"
open(p, "w").write(s.replace(old, old[:-2] + ', "--aggressiveness", "0.8"],'))
EOF
build b b2
expect b2 1 0 spot_keyframes
outputs b > "$WORK/b2.sha"
[ "$(diff "$WORK/b1.sha" "$WORK/b2.sha" | grep -c '^>')" -ge 1 ] || fail "the option change left every output as it was"
diff "$WORK/b1.sha" "$WORK/b2.sha" | grep '^[<>]' | grep -v spot_keyframes && fail "another asset changed"

step "machine B: one input mesh changes"
echo "# edited" >> "$WORK/b/$EXAMPLE/assets/models/trefoil.obj"
build b b3
expect b3 1 0 models/trefoil

step "machine A: the same edits come from the cache"
cp "$WORK/b/$EXAMPLE/assets/BUILD.bazel" "$WORK/a/$EXAMPLE/assets/BUILD.bazel"
cp "$WORK/b/$EXAMPLE/assets/models/trefoil.obj" "$WORK/a/$EXAMPLE/assets/models/trefoil.obj"
build a a2
expect a2 0 2
outputs a > "$WORK/a2.sha"
outputs b > "$WORK/b3.sha"
diff "$WORK/a2.sha" "$WORK/b3.sha" || fail "A and B differ after the same edits"

step "the rules refuse what would escape Bazel: file options in opts, clashing asset names"
BAD=$WORK/b/$EXAMPLE
mkdir -p "$BAD/bad_opts" "$BAD/bad_folder"
touch "$BAD/bad_opts/m.obj" "$BAD/bad_folder/m.obj" "$BAD/bad_folder/m.ply"
printf '%s\n' 'load("@stereotoon_rules//:defs.bzl", "stereotoon_bake")' \
  'stereotoon_bake(name = "m", src = "m.obj", opts = ["--cache", "/var/cache/x"])' \
  > "$BAD/bad_opts/BUILD.bazel"
printf '%s\n' 'load("@stereotoon_rules//:defs.bzl", "stereotoon_bake_folder")' \
  'stereotoon_bake_folder(name = "all_meshes", srcs = ["m.obj", "m.ply"])' \
  > "$BAD/bad_folder/BUILD.bazel"
for t in "bad_opts:m|opts must not contain --cache" "bad_folder:all_meshes|both give the target m"; do
  if bz b bad build --nobuild "//${t%%|*}" --color=no --curses=no > "$WORK/bad.log" 2>&1; then
    fail "//${t%%|*} was accepted"
  fi
  grep -q "${t#*|}" "$WORK/bad.log" || { cat "$WORK/bad.log"; fail "//${t%%|*}: no clear message"; }
  echo "  //${t%%|*} refused: $(grep -o "${t#*|}.*" "$WORK/bad.log" | head -1)"
done

step "hermeticity: the same bytes outside Bazel, other folder, absolute paths, 2 threads"
mkdir -p "$WORK/direct"
(cd "$WORK/direct" && "$BIN" bake "$WORK/a/$EXAMPLE/assets/models/trefoil.obj" \
  -o "$WORK/direct/trefoil.glb" --threads 2 -q --size 256x256)
cmp "$WORK/direct/trefoil.glb" "$WORK/a/$EXAMPLE/bazel-bin/assets/models/trefoil.glb" ||
  fail "the .glb baked outside Bazel differs"

if command -v strace >/dev/null 2>&1; then
  step "hermeticity: files the bake action opens (strace), with the action's own command and env"
  # Replay the logged spawn of models/trefoil in a folder holding only its declared inputs.
  python3 "$HERE/bazel_log.py" replay "$WORK/b3.json" "$WORK/b/$EXAMPLE" "$WORK/replay" > "$WORK/replay.sh"
  bash "$WORK/replay.sh" > "$WORK/replay.log" 2>&1 || { cat "$WORK/replay.log"; fail "the replayed action failed"; }
  # Opens, stats and failed lookups outside the system folders must be declared files.
  python3 "$HERE/check_trace.py" "$WORK/replay" "$WORK/replay/declared.txt"
  # The check can fail: with the mesh left out of the declared list it must object.
  grep -v 'trefoil.obj$' "$WORK/replay/declared.txt" > "$WORK/replay/declared_less.txt"
  if python3 "$HERE/check_trace.py" "$WORK/replay" "$WORK/replay/declared_less.txt" > "$WORK/check_less.log"; then
    fail "the trace check accepted an undeclared read of the mesh"
  fi
  grep -q "trefoil.obj" "$WORK/check_less.log" || fail "the trace check did not name the mesh"
else
  echo "NOTE: strace not installed: the undeclared-read check is skipped (the sandbox still ran)"
fi

step "glTF with an external buffer and texture: declared in data, cooked; undeclared, refused"
TEX=$WORK/b/$EXAMPLE/textured
if "$BIN" inspect "$TEX/trefoil_uv.gltf" > /dev/null 2>&1; then
  TARGET=//textured:trefoil_uv build b g1
  expect g1 1 0 trefoil_uv
  test -s "$WORK/b/$EXAMPLE/bazel-bin/textured/trefoil_uv.glb" || fail "trefoil_uv.glb missing"
  # The same asset with the texture left out of data: the sandbox does not have it.
  printf '%s\n' 'stereotoon_bake(name = "undeclared", src = "trefoil_uv.gltf",' \
    '    data = ["trefoil_uv.bin"], opts = ["--size", "256x256"], tags = ["manual"])' \
    >> "$TEX/BUILD.bazel"
  if bz b undeclared build //textured:undeclared --spawn_strategy="$STRATEGY" --color=no \
    --curses=no > "$WORK/undeclared.log" 2>&1; then
    fail "a bake with an undeclared texture succeeded"
  fi
  grep -q "stripes.png" "$WORK/undeclared.log" || { cat "$WORK/undeclared.log"; fail "no message naming the texture"; }
  echo "  undeclared texture: $(grep -o "images\[0\].*" "$WORK/undeclared.log" | head -1)"
else
  echo "NOTE: this stereotoon has no glTF input yet (issue 21): the glTF step is skipped"
fi

step "done: remote cache test passed ($N assets)"
