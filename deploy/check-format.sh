#!/usr/bin/env bash
# Fails when a C/C++ file of the project differs from .clang-format. Fix with:
#   git ls-files '*.h' '*.cc' '*.cpp' '*.c' | xargs clang-format -i
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
mapfile -t files < <(git ls-files --cached --others --exclude-standard -- '*.h' '*.hpp' '*.cc' '*.cpp' '*.c')
[ ${#files[@]} -eq 0 ] && exit 0
if ! clang-format --dry-run -Werror "${files[@]}" 2>/tmp/kvp-format.$$; then
  head -40 /tmp/kvp-format.$$ >&2
  rm -f /tmp/kvp-format.$$
  echo "check-format: files above differ from .clang-format" >&2
  exit 1
fi
rm -f /tmp/kvp-format.$$
