#!/usr/bin/env bash
# Fails when a module includes another module's private headers (anything under <module>/src),
# or when a stage reaches against the one-way flow of docs/ARCHITECTURE.md:
#   io -> dem -> scenario -> surface -> optimize -> calibrate, inventory -> report -> apps
# (ensemble uses io and scenario only: it expands scenarios and runs the binary on them).
# (surface, optimize and report read files and io values, never the engine or its drivers;
# flow reads run files through io only).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
status=0
modules=(io dem scenario ensemble surface optimize calibrate inventory flow report)
for m in "${modules[@]}"; do
  for sub in include src; do
    [[ -d $m/$sub ]] || { echo "boundary: module $m has no $m/$sub/" >&2; status=1; }
  done
done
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
# A module includes only the public headers of the modules it may use.
allow() {  # module, allowed...
  local m=$1; shift
  local allowed=" $m $* "
  for other in "${modules[@]}"; do
    [[ $allowed == *" $other "* ]] && continue
    if grep -rnE "#include +[\"<]silosense/$other/" "$m" 2>/dev/null; then
      echo "boundary: $m includes silosense/$other, against the one-way data flow" >&2
      status=1
    fi
  done
}
allow io
allow dem io
allow scenario io dem
allow ensemble io scenario
allow surface io
allow optimize io surface
allow calibrate io dem scenario surface optimize
allow inventory io surface optimize
allow flow io
allow report io surface optimize inventory flow
exit $status
