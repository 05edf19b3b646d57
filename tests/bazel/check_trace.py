#!/usr/bin/env python3
"""check_trace.py ROOT DECLARED: every path in ROOT/trace.txt (strace -e trace=%file of a
replayed bake action, run in ROOT; see bazel_log.py replay) that the action opened, stat'ed,
executed or even failed to find must be a declared input or output (listed in DECLARED,
relative to ROOT), a folder on the way to one, the atomic writer's temp file beside an
output, or a system path (/usr, /lib, /etc, /proc, /sys, /dev, /bin, /sbin). Exit 1 and the
offending paths otherwise. A failed lookup counts: a missing undeclared file is still a
dependency that would be read wherever it exists."""
import os
import re
import sys

SYSTEM = ("/usr/", "/lib", "/etc/", "/proc/", "/sys/", "/dev/", "/bin/", "/sbin/")
SYSTEM_DIRS = ("/", "/proc", "/sys", "/etc", "/usr", "/dev")
CALL = re.compile(r'^\d+\s+(\w+)\((?:AT_FDCWD, |\d+, )?"([^"]*)"')


def is_declared(path, declared):
    for d in declared:
        folder, name = os.path.split(d)
        if path == d or d.startswith(path + "/"):
            return True
        if os.path.dirname(path) == folder and (name + ".tmp.") in os.path.basename(path):
            return True
    return False


def main(root, declared_file):
    declared = set(open(declared_file).read().split())
    etc, bad = set(), set()
    for line in open(os.path.join(root, "trace.txt")):
        m = CALL.search(line)
        if not m:
            continue
        call, path = m.groups()
        if path.startswith(root + "/"):
            path = path[len(root) + 1:]
        if path in ("", ".", root) or path in SYSTEM_DIRS or root.startswith(path + "/") or \
                path.startswith(SYSTEM):
            if path.startswith("/etc/"):
                etc.add(path)
            continue
        if path.startswith("/") or not is_declared(path, declared):
            bad.add("%s %s" % (call, path))
    print("  system config looked up:", " ".join(sorted(etc)) or "none")
    if bad:
        print("FAIL: the bake touched undeclared paths:\n  " + "\n  ".join(sorted(bad)))
        return 1
    print("  every other path it touched is a declared input or output")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
