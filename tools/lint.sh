#!/usr/bin/env bash
# tools/lint.sh [FILE... | --changed [BASE]]: runs clang-tidy (the short list in .clang-tidy) on the .cpp files
# under the folders of tools/format-checked.txt (or the files named), with their headers, using a
# compile_commands.json from ${LINT_BUILD_DIR:-build}. Fails on any finding. LINT_JOBS sets the parallelism
# (default: nproc). --changed lints only what differs from BASE (default: the merge base of HEAD and
# origin/main, else main; HEAD^ when HEAD is that base, i.e. on main): each changed .cpp, and for each changed header its own .cpp or, lacking one, the
# first .cpp that includes it (a header is checked through a file that includes it).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${LINT_BUILD_DIR:-build}
[[ -f $build/compile_commands.json ]] || { echo "lint: no $build/compile_commands.json (configure first)"; exit 1; }
mapfile -t paths < <(grep -vE '^\s*(#|!|$)' tools/format-checked.txt)
if [[ ${1:-} == --changed ]]; then
  base=${2:-}
  if [[ -z $base ]]; then
    for ref in origin/main main; do
      base=$(git merge-base HEAD "$ref" 2>/dev/null) && break
    done
    # On main itself (HEAD is the merge base) lint what HEAD's commit brought: for a merge, the whole branch.
    [[ -n $base && $base == "$(git rev-parse HEAD)" ]] && base=$(git rev-parse -q --verify 'HEAD^' || true)
  fi
  [[ -n $base ]] && git rev-parse -q --verify "$base^{commit}" >/dev/null ||
    { echo "lint: --changed: no base commit (name one: tools/lint.sh --changed BASE)"; exit 1; }
  mapfile -t checked < <(bash tools/checked-files.sh '\.(cpp|hpp|h)$')
  mapfile -t checked_cpp < <(printf '%s\n' "${checked[@]}" | grep '\.cpp$')
  declare -A is_checked=()
  for f in "${checked[@]}"; do is_checked[$f]=1; done
  mapfile -t changed < <(git diff --name-only --diff-filter=d "$base" -- "${paths[@]}")
  files=()
  for f in "${changed[@]}"; do
    [[ -n ${is_checked[$f]:-} ]] || continue
    if [[ $f == *.cpp ]]; then
      files+=("$f")
    elif [[ -f ${f%.*}.cpp ]]; then
      files+=("${f%.*}.cpp")
    else
      includer=$(grep -lF "#include \"$f\"" "${checked_cpp[@]}" | head -1 || true)
      [[ -n $includer ]] && files+=("$includer")
    fi
  done
  mapfile -t files < <(printf '%s\n' "${files[@]}" | grep . | sort -u)
  echo "lint: --changed against ${base:0:12}: ${#changed[@]} changed files"
  ((${#files[@]})) || { echo "lint: clean (no C++ changed)"; exit 0; }
elif (($#)); then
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
printf '%s\n' "${known[@]}" | grep . | xargs -r -P "${LINT_JOBS:-$(nproc)}" -n 1 \
  clang-tidy -p "$build" --quiet --header-filter="^$PWD/($header_filter)" --extra-arg=-Wno-unknown-warning-option
echo "lint: clean"
