#!/usr/bin/env bash
# Are the artifacts of two revisions byte for byte the same? Runs the workflow of each config
# at REF and at the working tree's HEAD (each in a fresh clone of its own, so each runs its own
# code), then compares every artifact under results/ (the logs and benchmarks, which hold
# times, left out). Prints IDENTICAL, or the files that differ and exits 1.
#   bash scripts/same_artifacts.sh REF [CONFIG ...]     (default: config/config.yaml)
# It uses the python of PATH (activate the project's venv first: .venv/bin/activate).
set -euo pipefail
ref="${1:?usage: same_artifacts.sh REF [CONFIG ...]}"; shift
configs=("${@:-config/config.yaml}")
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
status=0
for side in ref new; do
    rev=$([ "$side" = ref ] && echo "$ref" || git -C "$repo" rev-parse HEAD)
    git clone -q "$repo" "$work/$side" && git -C "$work/$side" checkout -q "$rev"
done
for cfg in "${configs[@]}"; do
    for side in ref new; do
        (cd "$work/$side" && rm -rf results && python -m snakemake --cores 2 --configfile "$cfg" \
            > "$work/$side.log" 2>&1) || { echo "$side: the run of $cfg failed, see its log:"; \
            tail -20 "$work/$side.log"; exit 2; }
    done
    if diff -rq -x logs -x benchmarks -x .snakemake "$work/ref/results" "$work/new/results"; then
        echo "$cfg: IDENTICAL ($(find "$work/new/results" -type f -not -path '*/logs/*' \
            -not -path '*/benchmarks/*' | wc -l) files)"
    else
        status=1
    fi
done
exit $status
