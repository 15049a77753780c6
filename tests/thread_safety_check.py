#!/usr/bin/env python3
"""Clang's thread-safety analysis over the translation units that hold a Mutex.

The project builds with GCC, which ignores the annotations of core/thread_annotations.h. This
check parses, without code generation, every translation unit that locks a Mutex or includes a
header that declares one, with the build's own flags (compile_commands.json) and
-Wthread-safety -Werror: a member read or written without the mutex it is GUARDED_BY, or a
REQUIRES function called without it, fails the check.

Usage: thread_safety_check.py SOURCE_DIR BUILD_DIR [--clang clang++] [--only PATH_PART]
"""
import argparse
import concurrent.futures
import json
import os
import shlex
import subprocess
import sys

# What marks a file as taking part: it locks, declares what a lock guards, or includes the
# mutex.
MARKS = ('#include "core/mutex.h"', "MutexLock", "GUARDED_BY", "REQUIRES(")
# GCC options Clang does not know; they change code generation, not what is parsed.
GCC_ONLY = ("-fno-fat-lto-objects", "-flto=auto", "-fconcepts-diagnostics-depth")


def read(path):
    try:
        with open(path, encoding="utf-8") as f:
            return f.read()
    except OSError:
        return ""


def takes_part(path, source):
    """Whether the translation unit at `path`, or a project header it includes directly, uses
    the annotated mutex: a class's methods are then checked where they are defined."""
    text = read(path)
    if any(m in text for m in MARKS):
        return True
    for line in text.splitlines():
        if not line.startswith('#include "'):
            continue
        name = line.split('"')[1]
        for root in (os.path.dirname(path), source, os.path.join(source, "services", "lib"),
                     os.path.join(source, "services")):
            header = os.path.join(root, name)
            if os.path.isfile(header):
                if any(m in read(header) for m in MARKS):
                    return True
                break
    return False


def clang_command(entry, clang):
    args = entry.get("arguments") or shlex.split(entry["command"])
    out = [clang]
    skip = False
    for a in args[1:]:
        if skip:
            skip = False
            continue
        if a in ("-o", "-MF", "-MT", "-MQ"):
            skip = True
            continue
        if a in ("-c", "-MD", "-MMD") or a.startswith(GCC_ONLY):
            continue
        out.append(a)
    out += ["-fsyntax-only", "-Wthread-safety", "-Wthread-safety-beta", "-Werror=thread-safety",
            "-Wno-unknown-warning-option", "-Wno-unused-command-line-argument"]
    return out


def check(entry, clang):
    result = subprocess.run(clang_command(entry, clang), cwd=entry["directory"],
                            capture_output=True, text=True)
    # Only the analysis decides: other Clang warnings (GCC-tuned code) are not this check's.
    lines = [l for l in result.stderr.splitlines() if "thread-safety" in l or "error:" in l]
    return entry["file"], result.returncode, "\n".join(lines) if result.returncode else ""


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("source_dir")
    parser.add_argument("build_dir")
    parser.add_argument("--clang", default="clang++")
    parser.add_argument("--only", default="", help="check only files whose path contains this")
    options = parser.parse_args()
    source = os.path.realpath(options.source_dir)
    with open(os.path.join(options.build_dir, "compile_commands.json"), encoding="utf-8") as f:
        entries = json.load(f)
    seen, chosen = set(), []
    for entry in entries:
        path = os.path.realpath(os.path.join(entry["directory"], entry["file"]))
        if not path.startswith(source + os.sep) or path.startswith(
                os.path.realpath(options.build_dir) + os.sep):
            continue
        if path in seen or options.only not in path or not takes_part(path, source):
            continue
        seen.add(path)
        chosen.append(entry)
    if not chosen:
        print("thread-safety: no translation unit includes core/mutex.h; is the build configured?")
        return 1
    failures = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        for path, code, text in pool.map(lambda e: check(e, options.clang), chosen):
            if code != 0:
                failures += 1
                print(f"thread-safety: {os.path.relpath(path, source)}\n{text}")
    print(f"thread-safety: {len(chosen) - failures} of {len(chosen)} translation units pass "
          "Clang's -Wthread-safety")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
