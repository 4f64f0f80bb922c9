#!/usr/bin/env bash
# The Python package as a user meets it: a wheel built by maturin in a temporary copy of the
# repository, the copy removed, the wheel installed into a fresh virtual environment in another
# folder, and the package run there (python/checks/relocated.py: Swing, evaluate, both Gymnasium
# environments and the vector one, learn). The shipped arm and its demonstration are compiled
# into the wheel, so nothing of the checkout is needed.
#
#   scripts/check-relocated-wheel.sh PYTHON_WITH_MATURIN [NAC_SIM_BINARY]
#
# The copy's build shares this repository's target folder (CARGO_TARGET_DIR), so only Rapier,
# nac-sim and the extension compile; the binary (default target/release/nac-sim) gives the
# imitation swing's distance that the installed wheel must reproduce to the last digit.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
python=${1:?usage: $0 PYTHON_WITH_MATURIN [NAC_SIM_BINARY]}
binary=${2:-$repo/target/release/nac-sim}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

copy="$work/copy"
mkdir -p "$copy"
# The repository's files as a clone has them (without git: every file outside target/).
files() {
  if git -C "$repo" rev-parse --git-dir >/dev/null 2>&1; then
    (cd "$repo" && git ls-files -z --cached --others --exclude-standard)
  else
    (cd "$repo" && find . -path ./target -prune -o -path ./.git -prune -o -type f -print0)
  fi
}
files |
  while IFS= read -r -d '' file; do
    if [ -f "$repo/$file" ]; then
      mkdir -p "$copy/$(dirname "$file")"
      cp -p "$repo/$file" "$copy/$file"
    fi
  done
echo "relocated wheel: building in $copy"
CARGO_TARGET_DIR="$repo/target" "$python" -m maturin build --release --quiet \
  -m "$copy/python/Cargo.toml" -o "$work/wheels" >/dev/null
cp "$copy/python/checks/relocated.py" "$work/relocated.py"
rm -rf "$copy"
test ! -e "$copy"
echo "relocated wheel: $(basename "$work"/wheels/*.whl) built; the copy removed"

"$python" -m venv "$work/venv"
"$work/venv/bin/pip" install --quiet --disable-pip-version-check "$work"/wheels/*.whl
mkdir "$work/elsewhere"
cd "$work/elsewhere"
"$binary" swing --no-rrd --summary "$work/swing.json" >/dev/null
# The copy's build reuses artifacts of this checkout's (the same crates, hashed relative to
# their workspace), so paths of this checkout may be compiled in as well: where a private mount
# namespace can be made (root), the checkout is hidden behind an empty folder too.
mkdir "$work/empty"
run=(env HOME="$work/elsewhere" "$work/venv/bin/python" "$work/relocated.py" "$work/swing.json")
if unshare -m mount --bind "$work/empty" "$work/empty" 2>/dev/null; then
  echo "relocated wheel: running with $repo hidden"
  unshare -m sh -c 'mount --bind "$1" "$2" && test ! -e "$2/Cargo.toml" && shift 2 && exec "$@"' \
    sh "$work/empty" "$repo" "${run[@]}"
else
  echo "relocated wheel: running beside the checkout (no mount namespace here)"
  "${run[@]}"
fi
