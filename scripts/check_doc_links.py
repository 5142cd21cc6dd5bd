#!/usr/bin/env python3
"""Checks that every link to a heading of the repository's documents names a heading that exists.

Two forms are checked:
- `docs/<file>.md#<anchor>` (or `README.md#<anchor>`, `CHANGELOG.md#<anchor>`) anywhere in a
  tracked text file: comments, help texts, config footnotes, documents; resolved from the
  repository root; a list `docs/<file>.md#<a>, #<b>` names headings of the same file;
- Markdown links `](REL.md#anchor)` and `](#anchor)` in `.md` files, resolved from the file.

Anchors are GitHub's: the heading text lowercased, punctuation dropped (letters, digits, `_`, `-`
and spaces kept), spaces turned into `-`; a repeated heading gets `-1`, `-2`, ... A linked file that
does not exist is an error too. Exit status 1 on any broken link (CI runs it from .ci/run).

    scripts/check_doc_links.py [ROOT]   (default: the repository holding this script)
"""
import os
import pathlib
import re
import subprocess
import sys

ROOT_LINK = re.compile(
    r"(?<![\w./-])((?:docs/[\w./-]+|README|CHANGELOG)\.md)#([\w-]+)((?:,\s*#[\w-]+)*)")
MD_LINK = re.compile(r"\]\(([^)\s#]*\.md|)#([\w-]+)\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
SKIP_DIRS = {".git", "build", "results"}


def anchor(text):
    """GitHub's anchor of a heading's text."""
    text = re.sub(r"`([^`]*)`", r"\1", text)  # code spans keep their text
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)  # links keep their label
    text = text.strip().lower()
    text = "".join(c for c in text if c.isalnum() or c in "_- ")
    return text.replace(" ", "-")


def anchors_of(path, cache):
    """The set of anchors of a Markdown file (None when the file does not exist)."""
    if path not in cache:
        if not path.is_file():
            cache[path] = None
        else:
            seen, out, fence = {}, set(), False
            for line in path.read_text(encoding="utf-8").splitlines():
                if line.lstrip().startswith("```"):
                    fence = not fence
                    continue
                m = None if fence else HEADING.match(line)
                if m:
                    a = anchor(m.group(2))
                    n = seen.get(a, 0)
                    seen[a] = n + 1
                    out.add(a if n == 0 else f"{a}-{n}")
            cache[path] = out
    return cache[path]


def tracked_files(root):
    try:
        cmd = ["git", "-C", str(root), "ls-files", "-z"]
        out = subprocess.run(cmd, check=True, capture_output=True).stdout
        names = [n for n in out.decode().split("\0") if n]
    except (OSError, subprocess.CalledProcessError):
        names = [str(p.relative_to(root)) for p in root.rglob("*") if p.is_file()]
    return [n for n in names if not set(pathlib.PurePath(n).parts[:-1]) & SKIP_DIRS]


def main():
    here = pathlib.Path(__file__).resolve().parent.parent
    root = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else here
    cache, bad, n_links = {}, [], 0
    for name in tracked_files(root):
        path = root / name
        try:
            text = path.read_text(encoding="utf-8")
        except (UnicodeDecodeError, OSError):
            continue
        for lineno, line in enumerate(text.splitlines(), 1):
            links = [(root / f, a) for f, a0, more in ROOT_LINK.findall(line)
                     for a in [a0] + re.findall(r"#([\w-]+)", more)]
            if name.endswith(".md"):
                links += [((path.parent / f) if f else path, a) for f, a in MD_LINK.findall(line)]
            for target, a in links:
                n_links += 1
                found = anchors_of(target.resolve(), cache)
                shown = os.path.relpath(target.resolve(), root.resolve())
                if found is None:
                    bad.append(f"{name}:{lineno}: no file {shown}")
                elif a not in found:
                    bad.append(f"{name}:{lineno}: no heading #{a} in {shown}")
    for b in bad:
        print(b)
    print(f"check_doc_links: {n_links} links, {len(bad)} broken")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
