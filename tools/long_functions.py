#!/usr/bin/env python3
"""List the C++ functions longer than a limit (default 80 lines), body braces included.

Usage: tools/long_functions.py [--limit N] [paths...]   (default: the project's source folders)
A function is a brace block opened after a signature `name(...)` at namespace or class
level; lambdas and blocks inside a function count towards that function."""
import argparse
import os
import re
import sys

FOLDERS = ["core", "fem", "settings", "adapt", "plugin", "python", "tests", "bench", "fuzz"]
NOT_FUNCTIONS = re.compile(r"^\s*(namespace|class|struct|enum|union|extern|if|for|while|switch|do|else|try|catch)\b")


def strip(text):
    """Comments, string and character literals blanked out (line structure kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i)); i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j])); i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j])); i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (j - i - 1) + (c if j < n else "")); i = j + 1
        else:
            out.append(c); i += 1
    return "".join(out)


def functions(path):
    text = strip(open(path, encoding="utf-8", errors="replace").read())
    stack = []  # (kind, start line, name)
    header = ""
    line = 1
    for c in text:
        if c == "\n":
            line += 1
        if c == "{":
            inside_function = any(k == "f" for k, _, _ in stack)
            h = " ".join(header.split())
            m = re.search(r"([~\w:<>]+)\s*\([^;{}]*\)[^;{}()]*$", h)
            is_function = (not inside_function and m and not NOT_FUNCTIONS.match(h)
                           and not re.search(r"\]\s*\([^)]*\)[^()]*$", h) and not h.endswith("="))
            stack.append(("f" if is_function else "b", line, m.group(1) if is_function else ""))
            header = ""
        elif c == "}":
            if stack:
                kind, start, name = stack.pop()
                if kind == "f":
                    yield name, start, line - start + 1
            header = ""
        elif c == ";":
            header = ""
        else:
            header += c


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--limit", type=int, default=80)
    ap.add_argument("paths", nargs="*")
    args = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    paths = args.paths or [os.path.join(root, f) for f in FOLDERS]
    found = []
    for p in paths:
        for dirpath, _, files in os.walk(p) if os.path.isdir(p) else [(os.path.dirname(p), [], [os.path.basename(p)])]:
            for f in files:
                if f.endswith((".cpp", ".hpp", ".h", ".cc")):
                    full = os.path.join(dirpath, f)
                    for name, start, length in functions(full):
                        if length > args.limit:
                            found.append((length, os.path.relpath(full, root), start, name))
    for length, path, start, name in sorted(found, reverse=True):
        print(f"{length:5d}  {path}:{start}  {name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
