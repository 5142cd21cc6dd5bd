#!/usr/bin/env bash
# Formatting of the lines a change touches: clang-format (.clang-format) on the C++ lines changed
# since BASE, and .editorconfig's whitespace rules on every changed text file. Exit 1 with the
# needed diff when something is off. CI runs it against the previous commit.
#   scripts/check_format.sh [BASE]   (default HEAD~1; a shallow clone without it checks HEAD's files)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
base="${1:-HEAD~1}"
git rev-parse --verify -q "$base^{commit}" > /dev/null || base=$(git hash-object -t tree /dev/null)
status=0
cpp=$(git diff --name-only --diff-filter=AM "$base" -- '*.cpp' '*.hpp' | grep -v '^tests/data/' || true)
if [ -n "$cpp" ]; then
  # shellcheck disable=SC2086
  out=$(git clang-format --binary clang-format --diff --commit "$base" -- $cpp 2>&1 || true)
  if [ -n "$out" ] && ! grep -qE "^(no modified files to format|clang-format did not modify any files)" <<< "$out"; then
    echo "$out"
    echo "check_format: the changed C++ lines above are not formatted (git clang-format $base)" >&2
    status=1
  fi
fi
for f in $(git diff --name-only --diff-filter=AM "$base" | grep -vE '\.(png|mat|bin|json)$|^tests/data/|^results/' || true); do
  [ -f "$f" ] || continue
  if grep -nE '[[:space:]]+$' "$f" | grep -v '\.md:' > /dev/null && [[ "$f" != *.md ]]; then
    echo "check_format: $f has trailing whitespace" >&2
    status=1
  fi
  if [ -s "$f" ] && [ "$(tail -c 1 "$f" | od -An -c | tr -d ' ')" != '\n' ]; then
    echo "check_format: $f does not end with a newline" >&2
    status=1
  fi
  if grep -q $'\r' "$f"; then
    echo "check_format: $f has CR line ends" >&2
    status=1
  fi
done
[ $status -eq 0 ] && echo "check_format: the changed lines since $base are formatted"
exit $status
