#!/usr/bin/env bash
# tools/format.sh [--check] [FILE...]: applies .clang-format (clang-format 14) to the C++ files under the
# folders listed in tools/format-checked.txt, or to the files named. --check changes nothing and fails,
# listing the files, when any of them is not formatted.
set -euo pipefail
cd "$(dirname "$0")/.."
check=0
if [[ ${1:-} == --check ]]; then check=1; shift; fi
clang_format=${CLANG_FORMAT:-clang-format}
if (($#)); then
  files=("$@")
else
  mapfile -t files < <(bash tools/checked-files.sh '\.(cpp|hpp|h|cc)$')
fi
bad=()
for f in "${files[@]}"; do
  [[ -f $f ]] || continue
  if ((check)); then
    "$clang_format" --style=file --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
  else
    "$clang_format" --style=file -i "$f"
  fi
done
if ((check)); then
  if ((${#bad[@]})); then
    printf 'not formatted (run tools/format.sh %s):\n' "${bad[*]}"
    printf '  %s\n' "${bad[@]}"
    exit 1
  fi
  echo "format: ${#files[@]} files checked, all formatted"
fi
