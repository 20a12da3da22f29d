#!/usr/bin/env python3
"""No shipped file names a machine's absolute path.

Scans every file git tracks in the repository (every file under it, build and result
folders aside, when it is not a git checkout) for paths into a user's or a build
machine's folders (the root folders work, home, root, Users and mnt, or a Windows
Users folder): a shipped record, config or script that names one breaks, or says
something untrue, on a clone elsewhere. System paths (usr, tmp, dev) are not a machine's.
  portable_files.py REPO
"""
import os
import re
import subprocess
import sys

# Built from parts so that this file does not match itself.
MACHINE_PATH = re.compile(r"(?<![\w.~$-])(/(?:" + "|".join(["wo" + "rk", "ho" + "me", "ro" + "ot", "Us" + "ers", "mnt"]) +
                          r")/[\w.-]+|[A-Za-z]:\\\\?" + "Us" + r"ers\\)")


def self_test():
    bad = ['"config": "/' + 'work/main/configs/case1.toml"', "cd /" + "home/alice/swingup", "C:\\" + "Users\\bob\\x.toml",
           "x=/" + "root/build"]
    good = ["/usr/bin/gnuplot", "mktemp /tmp/swingup-XXXXXX", "../limited/case1.toml", "https://example.org/home/x",
            "configs/nominals/effort/case1.json", "$HOME/x", "~/work/x"]
    for s in bad:
        assert MACHINE_PATH.search(s), f"self-test: {s!r} not caught"
    for s in good:
        assert not MACHINE_PATH.search(s), f"self-test: {s!r} caught"


def tracked(repo):
    try:
        out = subprocess.run(["git", "-C", repo, "ls-files", "-z"], check=True, capture_output=True).stdout
        return [f for f in out.decode().split("\0") if f]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for d, dirs, names in os.walk(repo):
            dirs[:] = [x for x in dirs if not (x.startswith("build") or x in (".git", "results"))]
            files += [os.path.relpath(os.path.join(d, n), repo) for n in names]
        return files


def main():
    repo = sys.argv[1]
    self_test()
    files, hits = tracked(repo), []
    for f in files:
        path = os.path.join(repo, f)
        try:
            data = open(path, "rb").read()
        except OSError:
            continue  # a tracked file deleted in the work tree
        if b"\0" in data[:8192]:
            continue  # binary
        for n, line in enumerate(data.decode("utf-8", "replace").splitlines(), 1):
            m = MACHINE_PATH.search(line)
            if m:
                hits.append(f"{f}:{n}: {m.group(0)}")
    if not files:
        print("no files to scan: is", repo, "the repository?")
        return 1
    for h in hits:
        print("absolute machine path:", h)
    print(f"{len(files)} files scanned, {len(hits)} absolute machine paths")
    return 1 if hits else 0


if __name__ == "__main__":
    sys.exit(main())
