#!/usr/bin/env python3
"""tools/longest_functions.py [DIR ...] [--top N]

Lists the longest function bodies in the C++ sources (default: src include),
by line count, longest first.  A brace counter, not a parser: a function is a
brace block opened at namespace or class scope whose header holds '(' and is
not a type, namespace, enum or initialiser list.  Lambdas count as part of the
function that holds them.
"""
import argparse
import pathlib
import re

SKIP = re.compile(r"^\s*(namespace|struct|class|enum|union|extern)\b|=\s*$|=\s*\{")


def strip(line):
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])*'", "''", line)
    return line.split("//")[0]


def functions(path):
    lines = path.read_text(errors="replace").splitlines()
    out, stack, header = [], [], []
    for i, raw in enumerate(lines, 1):
        line = strip(raw)
        for ch in line:
            if ch == "{":
                text = " ".join(header + [line.split("{")[0]]).strip()
                in_function = any(kind == "fn" for kind, _, _ in stack)
                if not in_function and "(" in text and not SKIP.search(text):
                    name = re.findall(r"([~\w:]+)\s*\(", text)
                    stack.append(("fn", name[0] if name else text[:40], i))
                else:
                    stack.append(("block", "", i))
            elif ch == "}" and stack:
                kind, name, start = stack.pop()
                if kind == "fn":
                    out.append((i - start + 1, f"{path}:{start}", name))
        stripped = line.strip()
        if stripped.endswith((";", "{", "}")) or not stripped or stripped.startswith("#"):
            header = []
        else:
            header.append(stripped)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dirs", nargs="*", default=["src", "include"])
    ap.add_argument("--top", type=int, default=10)
    a = ap.parse_args()
    found = []
    for d in a.dirs:
        for p in sorted(pathlib.Path(d).rglob("*")):
            if p.suffix in (".cpp", ".hpp", ".h"):
                found += functions(p)
    for n, where, name in sorted(found, reverse=True)[: a.top]:
        print(f"{n:5d}  {name}  {where}")


if __name__ == "__main__":
    main()
