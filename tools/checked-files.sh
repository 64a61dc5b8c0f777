#!/usr/bin/env bash
# tools/checked-files.sh REGEX: the files under tools/format-checked.txt's folders (tracked, or new and not
# ignored) whose names match REGEX, less the `!path` exclusions; shared by tools/format.sh and tools/lint.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t paths < <(grep -vE '^\s*(#|!|$)' tools/format-checked.txt)
mapfile -t excluded < <(grep -E '^!' tools/format-checked.txt | sed 's/^!//')
git ls-files --cached --others --exclude-standard -- "${paths[@]}" | grep -E "$1" | sort -u | while read -r f; do
  skip=0
  for x in "${excluded[@]}"; do [[ $f == "$x" || $f == "$x"/* ]] && skip=1; done
  ((skip)) || [[ ! -f $f ]] || echo "$f"
done
