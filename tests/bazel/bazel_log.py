#!/usr/bin/env python3
"""Reads Bazel's --execution_log_json_file (a stream of JSON objects, one per spawn) for the
stereotoon bake actions (mnemonic StereotoonBake). Used by tests/bazel/remote_cache_test.sh
and scripts/bench-bazel.sh.

  bazel_log.py summary LOG
      prints "EXECUTED HITS TARGETS RUNNERS": bake spawns run, bake spawns served by the
      remote/disk cache, the targets run (comma-separated, "-" for none), their runners.
  bazel_log.py replay LOG WORKSPACE ROOT
      prints a shell script that copies the declared inputs of the first bake spawn out of
      WORKSPACE's execution root into ROOT (nothing else), writes ROOT/declared.txt (inputs
      and outputs, one per line) and reruns the spawn's exact command with exactly its
      environment under strace (file calls into ROOT/trace.txt).
"""
import json
import os
import shlex
import sys

MNEMONIC = "StereotoonBake"


def bake_spawns(path):
    text, i, dec = open(path).read(), 0, json.JSONDecoder()
    while True:
        while i < len(text) and text[i].isspace():
            i += 1
        if i >= len(text):
            return
        spawn, i = dec.raw_decode(text, i)
        if spawn.get("mnemonic") == MNEMONIC:
            yield spawn


def summary(log):
    executed, hits, runners = [], 0, set()
    for s in bake_spawns(log):
        if s.get("remoteCacheHit"):
            hits += 1
        else:
            executed.append(s.get("progressMessage", "?").split(":", 1)[-1])
            runners.add(s.get("runner", "?"))
    print(len(executed), hits, ",".join(sorted(executed)) or "-", ",".join(sorted(runners)) or "-")


def replay(log, workspace, root):
    spawn = next(bake_spawns(log))
    q = shlex.quote
    execroot = os.path.realpath(os.path.join(workspace, "bazel-" + os.path.basename(workspace)))
    lines = ["set -e", "mkdir -p %s" % q(root)]
    for inp in spawn["inputs"]:
        dst = os.path.join(root, inp["path"])
        lines.append("mkdir -p %s && cp -L %s %s" % (
            q(os.path.dirname(dst)), q(os.path.join(execroot, inp["path"])), q(dst)))
    for out in spawn["listedOutputs"]:
        lines.append("mkdir -p %s" % q(os.path.dirname(os.path.join(root, out))))
    declared = [i["path"] for i in spawn["inputs"]] + spawn["listedOutputs"]
    lines.append("printf '%%s\\n' %s > %s" % (" ".join(q(p) for p in declared),
                                              q(os.path.join(root, "declared.txt"))))
    env = " ".join(q(v["name"] + "=" + v["value"]) for v in spawn["environmentVariables"])
    lines.append("cd %s && env -i %s strace -f -qq -s 4096 -e trace=%%file -o %s %s" % (
        q(root), env, q(os.path.join(root, "trace.txt")),
        " ".join(q(a) for a in spawn["commandArgs"])))
    print("\n".join(lines))


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "summary":
        summary(sys.argv[2])
    elif len(sys.argv) == 5 and sys.argv[1] == "replay":
        replay(*sys.argv[2:])
    else:
        sys.exit(__doc__)
