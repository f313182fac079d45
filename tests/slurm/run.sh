#!/usr/bin/env bash
# `make test-slurm`: run the small test config through a real single-node SLURM
# (profiles/slurm, snakemake-executor-plugin-slurm) and locally, and check that
# every non-local job went through sbatch and that the results are bit-identical.
#
# Needs root on Debian (installs slurmctld slurmd slurm-client munge unless present,
# writes /etc/slurm/slurm.conf). Stops the daemons it started, by pid, on exit.
#
# Environment:
#   TEST_SLURM_CONFIG  config to build (default tests/config/test.yaml)
#   TEST_SLURM_POLL    seconds between the executor's status checks (default 5)
#   TEST_SLURM_KEEP=1  keep the work directories (printed at the end)
#   TEST_SLURM_SUMMARY write the JSON summary (job counts, wall times) to this file
#   TEST_SLURM_TARGETS targets to build instead of the default `all` (space separated)
#   VENV               virtual environment to use (default .venv of the repository)
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$REPO"
VENV="${VENV:-$REPO/.venv}"
SNAKEMAKE="$VENV/bin/snakemake"
PYTHON="$VENV/bin/python"
CONFIG="${TEST_SLURM_CONFIG:-tests/config/test.yaml}"
POLL="${TEST_SLURM_POLL:-5}"

# shellcheck source=tests/slurm/cluster.sh
source "$REPO/tests/slurm/cluster.sh"

[ -x "$SNAKEMAKE" ] || slurm_die "$SNAKEMAKE missing: run 'make test' (builds .venv) first"
[ -f "$CONFIG" ] || slurm_die "config $CONFIG not found"
partition="$(awk '/^ *slurm_partition:/ {print $2; exit}' profiles/slurm/config.yaml)"
[ -n "$partition" ] || slurm_die "profiles/slurm/config.yaml sets no slurm_partition"
SLURM_PARTITION="$partition"

WORK="$(mktemp -d "${TMPDIR:-/tmp}/brakefiv-test-slurm.XXXXXX")"
cleanup() {
    local rc=$?
    slurm_stop
    if [ "${TEST_SLURM_KEEP:-0}" = 1 ] || [ $rc -ne 0 ]; then
        slurm_log "work directories kept in $WORK"
    else
        rm -rf "$WORK"
    fi
    if [ $rc -eq 0 ]; then
        slurm_log "PASSED"
    else
        slurm_log "FAILED (exit $rc)"
    fi
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

slurm_install
slurm_configure
slurm_start
slurm_check_sbatch

export PYTHONHASHSEED=0 MPLBACKEND=Agg
common=(--snakefile "$REPO/Snakefile" --configfile "$CONFIG" --replace-workflow-config)
read -r -a targets <<<"${TEST_SLURM_TARGETS:-}"

now() { date +%s.%N; }

slurm_log "local build (-j2, profiles/default) into $WORK/local"
t0=$(now)
"$SNAKEMAKE" "${common[@]}" --directory "$WORK/local" --cores 2 "${targets[@]}" >"$WORK/local.log" 2>&1 \
    || { tail -50 "$WORK/local.log" >&2; slurm_die "local build failed (log $WORK/local.log)"; }
t1=$(now)

slurm_log "SLURM build (--profile profiles/slurm) into $WORK/slurm"
"$SNAKEMAKE" "${common[@]}" --directory "$WORK/slurm" --profile profiles/slurm \
    --slurm-init-seconds-before-status-checks "$POLL" "${targets[@]}" >"$WORK/slurm.log" 2>&1 \
    || { tail -80 "$WORK/slurm.log" >&2; slurm_die "SLURM build failed (log $WORK/slurm.log)"; }
t2=$(now)

summary="${TEST_SLURM_SUMMARY:-$WORK/summary.json}"
"$PYTHON" tests/slurm/check_run.py \
    --local "$WORK/local" --local-log "$WORK/local.log" \
    --slurm "$WORK/slurm" --slurm-log "$WORK/slurm.log" \
    --local-seconds "$(awk "BEGIN {print $t1 - $t0}")" --slurm-seconds "$(awk "BEGIN {print $t2 - $t1}")" \
    --summary "$summary" \
    || slurm_die "local and SLURM builds disagree (logs in $WORK)"
