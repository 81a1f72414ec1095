#!/usr/bin/env bash
# Fails when a tracked C++ file is not as clang-format (.clang-format) writes it; with --fix,
# rewrites them. Uses Debian 12's clang-format (14): other versions may format differently.
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.hpp' '*.cpp' '*.h' '*.cc')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
clang-format --dry-run --Werror "${files[@]}"
echo "format: ${#files[@]} files clang-format clean"
