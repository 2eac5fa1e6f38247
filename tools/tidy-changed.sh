#!/usr/bin/env bash
# Runs clang-tidy (run-clang-tidy, one clang-tidy per core) on the project's translation units
# that changed since the last commit where the full run (`cmake --build build/dev --target tidy`)
# was clean, the commit in .ci/tidy-baseline: the full run takes 6-7 minutes of CI, and a change
# rarely touches more than a few files. A translation unit is checked when its .cpp file or any
# file it includes (ninja's dependency records from BUILD_DIR's last build) differs from the
# baseline, committed or not; one that has no dependency record yet is checked too.
#
# The full run is the fallback, and the script says why, when the baseline is missing, malformed
# or not an ancestor of HEAD, when git or `ninja -t deps` is unavailable, and when .clang-tidy or
# the top-level build configuration (CMakeLists.txt, CMakePresets.json, cmake/) changed since the
# baseline.
# Move the baseline forward after a clean full run. The exit status is run-clang-tidy's.
#
# Usage: tools/tidy-changed.sh BUILD_DIR   (RUN_CLANG_TIDY and CLANG_TIDY override the binaries)
set -euo pipefail
build=$(realpath -m "${1:?usage: tools/tidy-changed.sh BUILD_DIR}")
cd "$(dirname "$0")/.."
source_dir=$(pwd -P)
run_clang_tidy=${RUN_CLANG_TIDY:-run-clang-tidy}
clang_tidy=${CLANG_TIDY:-clang-tidy}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# tidy REGEX: run-clang-tidy on the compilation database's files that match REGEX, then exit.
tidy() {
  local status=0
  "$run_clang_tidy" -clang-tidy-binary "$clang_tidy" -p "$build" -j "$(nproc)" -quiet "$1" \
    || status=$?
  exit "$status"
}

# full REASON: the `tidy` target's run (the same regex), saying why.
full() {
  echo "clang-tidy: full run: $1"
  tidy "^$source_dir/(control|learning|hal|firmware|tools)/.*[.]cpp\$"
}

if ! command -v git >/dev/null || ! top=$(git rev-parse --show-toplevel 2>/dev/null); then
  full "git is unavailable or $source_dir is not a git work tree"
fi
[ -f .ci/tidy-baseline ] || full "no .ci/tidy-baseline"
base=$(head -n 1 .ci/tidy-baseline)
if ! [[ $base =~ ^[0-9a-f]{40}$ ]] || grep -qvE '^(#|$)' <(tail -n +2 .ci/tidy-baseline); then
  full ".ci/tidy-baseline is not a 40-hex commit id followed by # comment lines"
fi
git merge-base --is-ancestor "$base" HEAD 2>/dev/null \
  || full "baseline $base is not an ancestor of HEAD"
short=$(git rev-parse --short "$base")

# Changed since the baseline: commits, the index and work tree, untracked files (paths from $top).
{
  git diff --name-only --no-renames "$base" HEAD
  git diff --name-only --no-renames HEAD
  git ls-files --others --exclude-standard --full-name
} | sort -u >"$tmp/changed"
# The flags every translation unit is compiled with are set at the top level (CMakeLists.txt,
# CMakePresets.json, cmake/); a folder's CMake files only list sources, and a new source is a
# changed file itself.
config=$(grep -m 1 -E '^(\.clang-tidy|CMakeLists\.txt|CMakePresets\.json|cmake/.*)$' \
  "$tmp/changed" || true)
[ -z "$config" ] || full "$config changed since $short"
ninja -C "$build" -t deps >"$tmp/deps" 2>"$tmp/deps.err" \
  || full "ninja -t deps failed in $build: $(head -n 1 "$tmp/deps.err")"

# Prints the number of candidate translation units, the regex for the selected ones (empty when
# none) and the selected files, one a line.
result=$(python3 - "$build" "$source_dir" "$top" "$tmp" <<'EOF'
import json, os, re, shlex, sys
build, source_dir, top, tmp = sys.argv[1:]
real = {}
def norm(path, base):  # the absolute real path, as `realpath -m` (cached: deps repeat a lot)
    path = os.path.join(base, path)
    if path not in real:
        real[path] = os.path.realpath(path)
    return real[path]
changed = {norm(p, top) for p in open(f"{tmp}/changed").read().splitlines() if p}
deps, current = {}, None  # object -> its dependencies; objects without a valid record are absent
for line in open(f"{tmp}/deps"):
    if line.startswith((" ", "\t")):
        if current is not None:
            current.append(line.strip())
    elif ": #deps " in line:
        obj = line.split(": #deps ")[0]
        current = deps.setdefault(norm(obj, build), []) if "(VALID)" in line else None
tu = re.compile("^" + re.escape(source_dir) + r"/(control|learning|hal|firmware|tools)/.*[.]cpp$")
candidates, selected = 0, []
for entry in json.load(open(f"{build}/compile_commands.json")):
    directory = entry["directory"]
    file = os.path.normpath(os.path.join(directory, entry["file"]))  # as run-clang-tidy sees it
    if not tu.search(file):
        continue
    candidates += 1
    obj = entry.get("output")  # CMake 3.25 writes no "output": the -o argument of the command
    if obj is None:
        args = entry.get("arguments") or shlex.split(entry["command"])
        obj = args[args.index("-o") + 1] if "-o" in args else ""
    obj = norm(obj, directory)
    if (norm(file, directory) in changed or obj not in deps
            or any(norm(d, build) in changed for d in deps[obj])):
        selected.append(file)
print(candidates)
print("^(" + "|".join(re.escape(f) for f in sorted(selected)) + ")$" if selected else "")
print("\n".join(sorted(selected)))
EOF
)
mapfile -t lines <<<"$result"
if [ -z "${lines[1]:-}" ]; then
  echo "clang-tidy: no translation unit changed since $short (${lines[0]} checked at the baseline)"
  exit 0
fi
files=("${lines[@]:2}")
echo "clang-tidy: ${#files[@]} of ${lines[0]} translation units changed since $short"
printf '  %s\n' "${files[@]#"$source_dir"/}"
tidy "${lines[1]}"
