#!/usr/bin/env bash
# Fails when a module includes another module's private headers (anything under <module>/src),
# or when a stage reaches against the one-way flow io -> dem -> surface -> optimize -> apps.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
status=0
modules=(io dem surface optimize)
for m in "${modules[@]}" apps tests bench; do
  [[ -d $m ]] || continue
  for other in "${modules[@]}"; do
    [[ $other == "$m" ]] && continue
    # Private headers are included by relative path or by the src/ folder of another module.
    if grep -rnE "#include +\"(\.\./)*${other}/src/|#include +<${other}/src/" "$m" 2>/dev/null; then
      echo "boundary: $m includes private headers of $other (use silosense/$other/... only)" >&2
      status=1
    fi
  done
done
# Upstream modules must not include downstream ones.
check_not() {  # module, forbidden...
  local m=$1; shift
  for f in "$@"; do
    if grep -rn "#include \"silosense/$f/" "$m" 2>/dev/null; then
      echo "boundary: $m includes silosense/$f, against the one-way data flow" >&2
      status=1
    fi
  done
}
check_not io dem surface optimize
check_not dem surface optimize
check_not surface dem optimize
check_not optimize dem
exit $status
