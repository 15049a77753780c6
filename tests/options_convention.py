#!/usr/bin/env python3
"""Every options struct follows one convention (docs/development.md, "Style").

A `struct <Name>Options` in a header under services/ or gateway/ declares
`bool IsValid(std::string* error) const`, and its definition names the struct in every message
it gives: through OptionsCheck("<Name>Options", error) (core/options_check.h), or with messages
that start with "<Name>Options.".

Usage: options_convention.py SOURCE_DIR
"""
import pathlib
import re
import sys

ROOTS = ("services", "gateway")
STRUCT = re.compile(r"^struct (\w+Options) \{", re.M)
DECL = "bool IsValid(std::string* error) const;"


def body_of(text, start):
    """The text of the braced block that opens at or after `start`."""
    i = text.index("{", start)
    depth = 0
    for j in range(i, len(text)):
        depth += (text[j] == "{") - (text[j] == "}")
        if depth == 0:
            return text[i:j + 1]
    return text[i:]


def main():
    root = pathlib.Path(sys.argv[1])
    sources = {p: p.read_text(encoding="utf-8") for r in ROOTS for p in (root / r).rglob("*.cpp")}
    failures, checked = [], 0
    for folder in ROOTS:
        for header in sorted((root / folder).rglob("*.h")):
            text = header.read_text(encoding="utf-8")
            for m in STRUCT.finditer(text):
                name = m.group(1)
                checked += 1
                where = header.relative_to(root)
                if DECL not in body_of(text, m.start()):
                    failures.append(f"{where}: {name} declares no `{DECL}`")
                    continue
                definition = f"bool {name}::IsValid(std::string* error) const"
                found = [(p, s) for p, s in sources.items() if definition in s]
                if not found:
                    failures.append(f"{where}: {name}::IsValid is not defined in a .cpp")
                    continue
                path, source = found[0]
                body = body_of(source, source.index(definition))
                messages = re.findall(r'\*error\s*=\s*"([^"]*)"', body)
                uses_check = re.search(r'OptionsCheck\s*\w*\s*[({]"%s", error[)}]' % name,
                                       body) is not None
                unnamed = [msg for msg in messages if not msg.startswith(name + ".")]
                if not uses_check and not messages and "IsValid(error)" not in body:
                    failures.append(f"{path.relative_to(root)}: {name}::IsValid gives no message")
                for msg in unnamed:
                    failures.append(f'{path.relative_to(root)}: {name}::IsValid says "{msg}" '
                                    f'without "{name}.<field>"')
    for f in failures:
        print(f)
    print(f"options_convention: {checked - len(failures)} of {checked} options structs follow "
          "the convention")
    return 1 if failures or checked < 10 else 0


if __name__ == "__main__":
    sys.exit(main())
