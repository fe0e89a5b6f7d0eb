#!/usr/bin/env bash
# Fails when a lower layer includes a higher layer's header
# (docs/architecture.md). Usage: check_layers.sh [ROOT]
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root"

# layer folder -> the include prefixes it may use
declare -A allowed=(
  [algo]="algo"
  [config]="config algo"
  [hal]="hal algo"
  [drivers]="drivers hal algo config"
  [sim]="sim drivers hal algo config"
  [app/core]="app/core drivers hal algo config"
  [app/hmi]="app/hmi app/core drivers hal algo config"
  [app/cli]="app/cli app/hmi app/core sim drivers hal algo config"
  [app/main]="app/cli"
)

violations=0
for layer in "${!allowed[@]}"; do
  [ -d "$layer" ] || continue
  while IFS= read -r -d '' file; do
    while IFS=: read -r lineno inc; do
      target=$(sed -E 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"([^"]+)".*/\1/' <<<"$inc")
      case "$target" in
        algo/*|config/*|hal/*|drivers/*|sim/*|app/*) ;;
        *) continue ;;  # system, third-party or same-folder include
      esac
      ok=0
      for prefix in ${allowed[$layer]}; do
        [[ "$target" == "$prefix"/* ]] && ok=1
      done
      # Only the simulator's commands may reach into sim/: `ovicut run`
      # and the rest of the command line are the controller of a real cell.
      if [ "$layer" = app/cli ] && [[ "$target" == sim/* ]]; then
        case "$file" in
          app/cli/cmd_sim*|app/cli/sim_cell/*) ;;
          *)
            echo "$file:$lineno: only the simulator's commands (app/cli/cmd_sim*, app/cli/sim_cell/) may include \"$target\""
            violations=$((violations + 1))
            continue ;;
        esac
      fi
      if [ "$ok" = 0 ]; then
        echo "$file:$lineno: layer '$layer' must not include \"$target\" (allowed: ${allowed[$layer]})"
        violations=$((violations + 1))
      fi
    done < <(grep -nE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$file" || true)
  done < <(find "$layer" -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' -o -name '*.in' \) -print0)
done

if [ "$violations" -gt 0 ]; then
  echo "layer check: $violations violation(s)"
  exit 1
fi
echo "layer check: no violations"
