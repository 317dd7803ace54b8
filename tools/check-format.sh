#!/usr/bin/env bash
# Fails when a tracked C/C++ source differs from .clang-format's style. --fix rewrites them.
set -euo pipefail
cd "$(dirname "$0")/.."
files=$(git ls-files '*.cpp' '*.hpp' '*.h' '*.cc' 2>/dev/null || true)
[ -n "$files" ] || { echo "check-format: no tracked C/C++ sources (not a git checkout?)" >&2; exit 1; }
# A missing formatter is a failure, not a pass (tools/setup-deps.sh installs it).
command -v clang-format >/dev/null 2>&1 ||
  { echo "check-format: clang-format is missing (package clang-format; tools/setup-deps.sh installs it)" >&2; exit 1; }
if [ "${1:-}" = "--fix" ]; then
  echo "$files" | xargs clang-format -i
  exit 0
fi
# clang-format's own failure (it could not run, a file it cannot read) fails the check too.
out=$(echo "$files" | xargs clang-format --dry-run 2>&1) ||
  { echo "check-format: clang-format failed:" >&2; echo "$out" | head -20 >&2; exit 1; }
bad=$(echo "$out" | grep -o '^[^:]*:[0-9]*:' | cut -d: -f1 | sort -u || true)
if [ -n "$bad" ]; then
  echo "check-format: these files are not clang-formatted (run tools/check-format.sh --fix):" >&2
  echo "$bad" >&2
  exit 1
fi
echo "check-format: $(echo "$files" | wc -l) files clean"
