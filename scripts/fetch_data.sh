#!/usr/bin/env bash
# Downloads the public datasets imubench uses from their original sources into a data root, checks
# every file's SHA-256 against the committed manifest (data/manifest.tsv) and prints each dataset's
# licence. Files already present with the right sum are kept. See data/README.md for provenance.
#   scripts/fetch_data.sh [DIR]            fetch into DIR (default $IMUBENCH_DATA, else ../shared/data)
#   scripts/fetch_data.sh --verify DIR     only check DIR against the manifest (no network)
# Exit status 1 when a file is missing or its sum differs (after fetching).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
manifest="$here/data/manifest.tsv"
verify=0
if [ "${1:-}" = "--verify" ]; then verify=1; shift; fi
dir="${1:-${IMUBENCH_DATA:-$here/../shared/data}}"
mkdir -p "$dir"
fetch() {  # URL DEST
  if command -v curl > /dev/null; then curl -fsSL --retry 2 -o "$2" "$1"
  elif command -v wget > /dev/null; then wget -q -O "$2" "$1"
  else echo "fetch_data: neither curl nor wget is installed" >&2; return 1; fi
}
ok=0; bad=0; manual=0
declare -A licence
while IFS=$'\t' read -r sum path url lic; do
  case "$sum" in ''|'#'*) continue ;; esac
  key="${path%%/*}"; [ "$key" = calibration ] && key="$(cut -d/ -f1-2 <<< "$path")"
  licence["$key"]="$lic"
  dest="$dir/$path"
  if [ -f "$dest" ] && [ "$(sha256sum "$dest" | cut -d' ' -f1)" = "$sum" ]; then ok=$((ok + 1)); continue; fi
  if [ "$verify" = 0 ] && [[ "$url" == http* ]]; then
    mkdir -p "$(dirname "$dest")"
    if fetch "$url" "$dest.part" && [ "$(sha256sum "$dest.part" | cut -d' ' -f1)" = "$sum" ]; then
      mv "$dest.part" "$dest"; ok=$((ok + 1)); echo "fetched $path"; continue
    fi
    rm -f "$dest.part"
    echo "fetch_data: $path: download from $url failed or its SHA-256 differs from the manifest" >&2
  elif [ "$verify" = 0 ]; then
    manual=$((manual + 1))
    echo "fetch_data: $path: no direct download ($url); see data/README.md for its source" >&2
  fi
  if [ -f "$dest" ]; then echo "fetch_data: $path: SHA-256 differs from the manifest" >&2; else echo "fetch_data: $path: missing" >&2; fi
  bad=$((bad + 1))
done < "$manifest"
echo "licences (cite each source; data/README.md):"
for d in $(printf '%s\n' "${!licence[@]}" | sort); do printf '  %-30s %s\n' "$d" "${licence[$d]}"; done
echo "fetch_data: $ok files ok, $bad missing or different ($manual without a direct download) in $dir"
[ "$bad" -eq 0 ]
