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
existing=()
for f in "${files[@]}"; do [[ -f $f ]] && existing+=("$f"); done
files=("${existing[@]}")
((${#files[@]})) || { echo "format: no files"; exit 0; }
bad=()
if ((check)); then
  # One clang-format process for all files (a process per file took minutes on a loaded 2-core host); the
  # files to fix are those its diagnostics name ("FILE:LINE:COL: error: code should be clang-formatted").
  report=$("$clang_format" --style=file --dry-run -Werror "${files[@]}" 2>&1) || true
  mapfile -t bad < <(grep -oE '^[^:]+:[0-9]+:[0-9]+: error' <<<"$report" | cut -d: -f1 | sort -u)
  if ((${#bad[@]} == 0)) && grep -q 'error' <<<"$report"; then
    echo "$report"
    exit 1
  fi
else
  "$clang_format" --style=file -i "${files[@]}"
fi
if ((check)); then
  if ((${#bad[@]})); then
    printf 'not formatted (run tools/format.sh %s):\n' "${bad[*]}"
    printf '  %s\n' "${bad[@]}"
    exit 1
  fi
  echo "format: ${#files[@]} files checked, all formatted"
fi
