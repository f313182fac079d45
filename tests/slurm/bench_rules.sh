#!/usr/bin/env bash
# Measure every rule with Snakemake's benchmark: directive (BRAKEFIV_BENCHMARK=1, see
# workflow/rules/cluster.smk) on a config (default tests/config/test.yaml) and print
# the per-rule table of docs/performance-cluster.md.
#
# Usage: bash tests/slurm/bench_rules.sh [config] [workdir]
# If the Snakefile does not include workflow/rules/cluster.smk yet, the build runs
# from a temporary mirror of the repository (symlinks) whose Snakefile adds it.
set -euo pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
VENV="${VENV:-$REPO/.venv}"
CONFIG="$(realpath "${1:-$REPO/tests/config/test.yaml}")"
WORK="${2:-$(mktemp -d "${TMPDIR:-/tmp}/brakefiv-bench-rules.XXXXXX")}"
mkdir -p "$WORK"

SNAKEFILE="$REPO/Snakefile"
if ! grep -q 'rules/cluster.smk' "$SNAKEFILE"; then
    MIRROR="$(mktemp -d "${TMPDIR:-/tmp}/brakefiv-mirror.XXXXXX")"
    trap 'rm -rf "$MIRROR"' EXIT
    for f in "$REPO"/* "$REPO"/.venv; do
        [ "$(basename "$f")" = Snakefile ] || ln -s "$f" "$MIRROR/"
    done
    { cat "$SNAKEFILE"; printf '\n\ninclude: "workflow/rules/cluster.smk"\n'; } >"$MIRROR/Snakefile"
    SNAKEFILE="$MIRROR/Snakefile"
fi

cd "$REPO"
PYTHONHASHSEED=0 MPLBACKEND=Agg BRAKEFIV_BENCHMARK=1 "$VENV/bin/snakemake" \
    --snakefile "$SNAKEFILE" --directory "$WORK" --configfile "$CONFIG" --replace-workflow-config \
    --cores 1 >"$WORK/bench.log" 2>&1 || { tail -40 "$WORK/bench.log" >&2; exit 1; }
"$VENV/bin/python" "$REPO/tests/slurm/rule_benchmarks.py" "$WORK" --json "$WORK/rule_benchmarks.json"
echo "work directory: $WORK" >&2
