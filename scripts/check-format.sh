#!/usr/bin/env bash
# Checks the C++ sources against .clang-format (clang-format 14, the Debian 12
# package): lists every file that would change and exits 1 if any would.
# Usage: scripts/check-format.sh            every tracked *.cpp and *.h
#        scripts/check-format.sh FILE...    those files
#        scripts/check-format.sh --fix [FILE...]   reformat in place
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cf="${CLANG_FORMAT:-clang-format-14}"
command -v "$cf" >/dev/null || { echo "check-format: $cf not found (scripts/install-deps.sh installs it)" >&2; exit 2; }
fix=0
if [ "${1:-}" = "--fix" ]; then fix=1; shift; fi
if [ $# -gt 0 ]; then
  files=("$@")
else
  cd "$root"
  if git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    mapfile -t files < <(git -C "$root" ls-files '*.cpp' '*.h')
  else
    mapfile -t files < <(find apps bench examples fuzz include python src tests -name '*.cpp' -o -name '*.h' | sort)
  fi
fi
bad=0
for f in "${files[@]}"; do
  if [ $fix = 1 ]; then
    "$cf" --style=file:"$root/.clang-format" -i "$f"
  elif ! "$cf" --style=file:"$root/.clang-format" --dry-run -Werror "$f" >/dev/null 2>&1; then
    echo "check-format: $f is not formatted (scripts/check-format.sh --fix $f)"
    bad=1
  fi
done
[ $fix = 1 ] || [ $bad = 0 ] || exit 1
echo "check-format: ${#files[@]} file(s) formatted as .clang-format says"
