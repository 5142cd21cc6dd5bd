#!/usr/bin/env python3
"""Lists functions longer than a limit (default 120 lines) in C++ sources outside tests/.

A brace-matching reader, not a compiler: a function is a `{` that ends a line whose statement
looks like a signature (a `)` before the brace, no control keyword), counted to its matching `}`.
Lambdas and class bodies count towards the function that holds them. Exit status 1 when any
function is over the limit (CI runs it; docs/architecture.md, "Code shape").

    scripts/check_function_length.py [--max N] [DIR ...]   (default: algorithms synth experiments bench)
"""
import argparse
import pathlib
import re
import sys

CONTROL = re.compile(r"^\s*(if|for|while|switch|do|else|try|catch|namespace|class|struct|enum|union)\b")


def strip(text):
    """Removes comments and string/char literals, keeping the line structure."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append('""' + "\n" * text.count("\n", i, j))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    lines = strip(path.read_text(errors="replace")).split("\n")
    stack = []  # (line index, is_function)
    statement = ""
    for ln, line in enumerate(lines):
        for ch in line:
            if ch == "{":
                sig = statement.strip()
                # A signature ends with `)`, perhaps followed by qualifiers or a trailing return type.
                ends_like_signature = re.search(r"\)\s*(const|override|noexcept|final|->[^;{]*|\s)*$", sig) is not None
                last_line = sig.split("\n")[-1]
                is_fn = ends_like_signature and not CONTROL.match(last_line) and "=" not in sig.split("(")[0]
                inside_fn = any(f for _, f in stack)
                stack.append((ln, is_fn and not inside_fn))
                statement = ""
            elif ch == "}":
                if stack:
                    start, is_fn = stack.pop()
                    if is_fn:
                        yield start + 1, ln - start + 1
                statement = ""
            elif ch == ";":
                statement = ""
            else:
                statement += ch
        statement += "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--max", type=int, default=120)
    ap.add_argument("dirs", nargs="*", default=["algorithms", "synth", "experiments", "bench"])
    a = ap.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    over = []
    for d in a.dirs:
        for p in sorted((root / d).rglob("*")):
            if p.suffix in (".cpp", ".hpp", ".h", ".cc") and p.is_file():
                for start, length in functions(p):
                    if length > a.max:
                        over.append((length, f"{p.relative_to(root)}:{start}"))
    for length, where in sorted(over, reverse=True):
        print(f"{where}: {length} lines")
    if over:
        print(f"check_function_length: {len(over)} function(s) over {a.max} lines", file=sys.stderr)
        return 1
    print(f"check_function_length: no function over {a.max} lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())
