#!/usr/bin/env bash
# tools/lint.sh [FILE...]: runs clang-tidy (the short list in .clang-tidy) on the .cpp files under the folders
# of tools/format-checked.txt (or the files named), with their headers, using a compile_commands.json from
# ${LINT_BUILD_DIR:-build}. Fails on any finding. LINT_JOBS sets the parallelism (default: nproc).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${LINT_BUILD_DIR:-build}
[[ -f $build/compile_commands.json ]] || { echo "lint: no $build/compile_commands.json (configure first)"; exit 1; }
mapfile -t paths < <(grep -vE '^\s*(#|!|$)' tools/format-checked.txt)
if (($#)); then
  files=("$@")
else
  mapfile -t files < <(bash tools/checked-files.sh '\.cpp$')
fi
# Only the compiled files the build knows (a file outside the build, such as a fuzz target in a build without
# SURVEYOR_FUZZ, has no command line).
known=()
for f in "${files[@]}"; do
  grep -q "\"file\": \"$PWD/$f\"" "$build/compile_commands.json" && known+=("$f")
done
# Headers are checked when they belong to a checked folder.
header_filter="$(printf '%s|' "${paths[@]}" | sed 's/|$//')"
echo "lint: clang-tidy on ${#known[@]} files (${#files[@]} listed), headers matching ^$PWD/($header_filter)"
printf '%s\n' "${known[@]}" | xargs -P "${LINT_JOBS:-$(nproc)}" -n 1 \
  clang-tidy -p "$build" --quiet --header-filter="^$PWD/($header_filter)" --extra-arg=-Wno-unknown-warning-option
echo "lint: clean"
