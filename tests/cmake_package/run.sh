#!/usr/bin/env bash
# CMake package test (issue 10): install stereotoon into a temporary prefix, configure the
# example game project against it with Ninja, build, check the outputs, touch one input and
# check that only that asset is rebuilt.
#   run.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
BUILD=$1
SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cmake --install "$BUILD" --prefix "$WORK/prefix" >/dev/null
cp -r "$SRC/tests/cmake_package/example" "$WORK/example"
mkdir -p "$WORK/example/models"
# Two small meshes: the default asset and a copy (different bytes so outputs differ).
cp "$SRC/assets/spot.obj" "$WORK/example/models/a.obj"
{ echo "# copy"; cat "$SRC/assets/spot.obj"; } > "$WORK/example/models/b.obj"
cmake -S "$WORK/example" -B "$WORK/build" -G Ninja -DCMAKE_PREFIX_PATH="$WORK/prefix" >/dev/null
ninja -C "$WORK/build" > "$WORK/first.log"
for s in a b; do
  test -s "$WORK/build/assets/$s.glb" || { echo "FAIL: $s.glb missing"; exit 1; }
  test -s "$WORK/build/assets/$s.glb.d" || { echo "FAIL: $s.glb.d missing"; exit 1; }
done
grep -q "models/a.obj" "$WORK/build/assets/a.glb.d" || { echo "FAIL: depfile lacks the input"; exit 1; }
# Nothing to do on a second run.
ninja -C "$WORK/build" > "$WORK/second.log"
if grep -q "baking" "$WORK/second.log"; then echo "FAIL: second build rebuilt something"; cat "$WORK/second.log"; exit 1; fi
# Touch one input: only that asset is rebuilt.
sleep 1
touch "$WORK/example/models/b.obj"
ninja -C "$WORK/build" > "$WORK/third.log"
grep -q "baking b" "$WORK/third.log" || { echo "FAIL: b was not rebuilt"; cat "$WORK/third.log"; exit 1; }
if grep -q "baking a" "$WORK/third.log"; then echo "FAIL: a was rebuilt too"; exit 1; fi
# Touch the views file: both are rebuilt.
touch "$WORK/example/views.json"
ninja -C "$WORK/build" > "$WORK/fourth.log"
[ "$(grep -c baking "$WORK/fourth.log")" -eq 2 ] || { echo "FAIL: views change did not rebuild both"; exit 1; }
echo "cmake package test passed"
