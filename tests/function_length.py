#!/usr/bin/env python3
"""The function-length rule of docs/development.md: no production function over LIMIT lines.

  function_length.py PROJECT_ROOT [--limit 120] [--list]

C++ functions are measured with Universal Ctags (their first and last line); the web app's
`function` declarations by matching their braces. Functions still over the limit are listed in
tests/function_length_known.txt with the length they had; the rule fails when a function not
in it goes over the limit, or one in it grows. A function brought under the limit must leave
the list (it fails too, so that the list only shrinks).
"""
import json
import re
import subprocess
import sys
from pathlib import Path

CPP_ROOTS = ["gateway", "services", "firmware"]
JS_ROOTS = ["webapp/lib", "webapp/app", "webapp/dashboard"]
JS_FUNCTION = re.compile(r"^\s*(export\s+)?(async\s+)?function\s*\*?\s*(\w+)\s*\(")


def cpp_functions(root):
    out = subprocess.run(
        ["ctags", "--kinds-c++=f", "--fields=+ne", "--output-format=json", "-R", "-f", "-",
         *CPP_ROOTS], cwd=root, capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        tag = json.loads(line)
        if tag.get("_type") != "tag" or "end" not in tag or "line" not in tag:
            continue
        if tag["name"].startswith("__anon"):
            continue  # a lambda: counted in the function that holds it
        yield tag["path"], tag["name"], tag["end"] - tag["line"] + 1


def js_functions(root):
    for folder in JS_ROOTS:
        for path in sorted((root / folder).rglob("*.js")):
            lines = path.read_text(encoding="utf-8").splitlines()
            for i, text in enumerate(lines):
                m = JS_FUNCTION.match(text)
                if not m:
                    continue
                # The body is the first brace after the parameter list closes: a parameter
                # list may hold braces of its own (destructuring, defaults).
                parens, params_closed, depth, opened = 0, False, 0, False
                for j in range(i, len(lines)):
                    code = re.sub(r"(['\"`]).*?\1", "", lines[j])  # braces in strings
                    for c in code:
                        if not params_closed:
                            parens += (c == "(") - (c == ")")
                            params_closed = c == ")" and parens == 0
                        elif c == "{":
                            depth, opened = depth + 1, True
                        elif c == "}" and opened:
                            depth -= 1
                        if opened and depth == 0:
                            break
                    if opened and depth <= 0:
                        yield str(path.relative_to(root)), m.group(3), j - i + 1
                        break


def main():
    args = sys.argv[1:]
    root = Path(args[0]).resolve()
    limit = int(args[args.index("--limit") + 1]) if "--limit" in args else 120
    known = {}
    known_file = root / "tests" / "function_length_known.txt"
    for line in known_file.read_text(encoding="utf-8").splitlines():
        if line.strip() and not line.startswith("#"):
            path, name, length = line.split()
            known[(path, name)] = int(length)
    measured = {}
    for path, name, length in [*cpp_functions(root), *js_functions(root)]:
        if "/tests/" in f"/{path}" or path.startswith("tests/"):
            continue
        key = (path, name)
        measured[key] = max(measured.get(key, 0), length)
    if len(measured) < 200:
        print(f"function_length.py: only {len(measured)} functions found; is ctags there?")
        return 2
    over = sorted(((n, k) for k, n in measured.items() if n > limit), reverse=True)
    if "--list" in args:
        for n, (path, name) in over:
            print(f"{n:5d} {path} {name}")
    failures = []
    for n, key in over:
        if key not in known:
            failures.append(f"{key[0]}: {key[1]} is {n} lines, over {limit}")
        elif n > known[key]:
            failures.append(f"{key[0]}: {key[1]} grew from {known[key]} to {n} lines")
    for key, n in known.items():
        if measured.get(key, 0) <= limit:
            failures.append(f"{key[0]}: {key[1]} is within {limit} lines now: take it off "
                            f"{known_file.name}")
    for f in failures:
        print(f)
    print(f"{len(over)} production functions over {limit} lines, {len(known)} listed as known")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
