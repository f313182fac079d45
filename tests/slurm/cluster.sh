# shellcheck shell=bash
# Single-node SLURM on this machine, for `make test-slurm` (tests/slurm/run.sh).
# Source this file, then call: slurm_install, slurm_configure, slurm_start,
# slurm_check_sbatch and (from a trap) slurm_stop.
#
# Needs root on Debian without systemd. Only the daemons started by this shell
# are stopped, by the process ids recorded when they were started.

SLURM_HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
SLURM_CONF_PATH=/etc/slurm/slurm.conf
SLURM_MARKER="# Single-node SLURM for \`make test-slurm\`"
SLURM_PARTITION="${SLURM_PARTITION:-debug}"
SLURM_PACKAGES=(slurmctld slurmd slurm-client munge)
# PIDs of the daemons this shell started (name:pid ...).
SLURM_STARTED=()

slurm_die() {
    echo "test-slurm: ERROR: $*" >&2
    exit 1
}

slurm_log() {
    echo "test-slurm: $*" >&2
}

# 1. Install the Debian packages unless all of them are installed already.
slurm_install() {
    [ "$(id -u)" = 0 ] || slurm_die "must run as root (installs packages, writes $SLURM_CONF_PATH)"
    local missing=()
    local p
    for p in "${SLURM_PACKAGES[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
    done
    if [ ${#missing[@]} -eq 0 ]; then
        slurm_log "packages present (${SLURM_PACKAGES[*]}): skipping apt-get"
    else
        slurm_log "installing ${missing[*]}"
        apt-get update -qq || slurm_die "apt-get update failed"
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" \
            || slurm_die "apt-get install ${missing[*]} failed"
    fi
    local c
    for c in munged slurmctld slurmd sbatch squeue sinfo scontrol srun; do
        command -v "$c" >/dev/null || slurm_die "$c not on PATH after installing ${SLURM_PACKAGES[*]}"
    done
}

# 2. Render tests/slurm/slurm.conf.in to /etc/slurm/slurm.conf for this host.
#    Refuses to overwrite a slurm.conf that this script did not write.
slurm_configure() {
    local host cpus mem_total mem
    host="$(hostname -s)"
    cpus="$(nproc)"
    mem_total=$(( $(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024 ))
    # Above every mem_mb requested by profiles/slurm (SLURM_MIN_MEM_MB), even on a
    # small machine; slurmd accepts it because of SlurmdParameters=config_overrides.
    mem=$(( mem_total > ${SLURM_MIN_MEM_MB:-8192} ? mem_total : ${SLURM_MIN_MEM_MB:-8192} ))
    if [ -f "$SLURM_CONF_PATH" ] && ! grep -qF "$SLURM_MARKER" "$SLURM_CONF_PATH"; then
        slurm_die "$SLURM_CONF_PATH exists and was not written by tests/slurm; move it away first"
    fi
    mkdir -p /etc/slurm /var/lib/slurm/slurmctld /var/lib/slurm/slurmd /var/log/slurm
    chown slurm:slurm /var/lib/slurm/slurmctld /var/log/slurm
    sed -e "s/@HOST@/$host/g" -e "s/@CPUS@/$cpus/g" -e "s/@MEM@/$mem/g" \
        -e "s/^PartitionName=debug /PartitionName=$SLURM_PARTITION /" \
        "$SLURM_HERE/slurm.conf.in" >"$SLURM_CONF_PATH.tmp"
    mv "$SLURM_CONF_PATH.tmp" "$SLURM_CONF_PATH"
    chmod 644 "$SLURM_CONF_PATH"
    SLURM_NODE="$host"
    SLURM_REAL_MEMORY="$mem"
    slurm_log "wrote $SLURM_CONF_PATH: node $host, CPUs=$cpus, RealMemory=$mem MB, partition $SLURM_PARTITION"
    # munge: a key readable only by the munge user, and its runtime directories.
    if [ ! -s /etc/munge/munge.key ]; then
        dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null
    fi
    chown munge:munge /etc/munge/munge.key
    chmod 400 /etc/munge/munge.key
    mkdir -p /run/munge /var/log/munge /var/lib/munge
    chown munge:munge /run/munge /var/log/munge /var/lib/munge
    chmod 755 /run/munge
}

_pid_alive() {
    [ -n "$1" ] && kill -0 "$1" 2>/dev/null
}

_pid_from_file() {
    [ -s "$1" ] && tr -dc '0-9' <"$1"
}

# Start one daemon unless the pid in its pid file is alive; record what we start.
_start_daemon() {
    local name="$1" pidfile="$2"
    shift 2
    local pid
    pid="$(_pid_from_file "$pidfile" || true)"
    if _pid_alive "$pid"; then
        slurm_log "$name already running (pid $pid): reusing it, it will not be stopped"
        return 0
    fi
    rm -f "$pidfile"
    "$@" || slurm_die "could not start $name ($*)"
    local i
    for i in $(seq 1 100); do
        pid="$(_pid_from_file "$pidfile" || true)"
        _pid_alive "$pid" && break
        sleep 0.1
    done
    _pid_alive "$pid" || slurm_die "$name did not start (no live pid in $pidfile); see its log under /var/log"
    SLURM_STARTED+=("$name:$pid")
    slurm_log "started $name (pid $pid)"
}

# 3. Start munged, slurmctld and slurmd as daemons and wait for an idle node.
slurm_start() {
    _start_daemon munged /run/munge/munged.pid runuser -u munge -- /usr/sbin/munged
    munge -n | unmunge >/dev/null || slurm_die "munge credential round trip failed"
    _start_daemon slurmctld /run/slurmctld.pid /usr/sbin/slurmctld
    _start_daemon slurmd /run/slurmd.pid /usr/sbin/slurmd
    local i state=""
    for i in $(seq 1 60); do
        state="$(sinfo -h -N -n "$SLURM_NODE" -o '%T' 2>/dev/null || true)"
        case "$state" in
            idle | mixed | allocated) break ;;
            down* | drain* | inval*) scontrol update nodename="$SLURM_NODE" state=resume 2>/dev/null || true ;;
        esac
        sleep 1
    done
    [ "$state" = idle ] || [ "$state" = mixed ] || [ "$state" = allocated ] \
        || slurm_die "node $SLURM_NODE not idle after 60 s (state '${state}'); see /var/log/slurm/*.log"
    slurm_log "node $SLURM_NODE is $state"
    # A slurmctld started here restores the jobs of earlier runs from its state
    # directory; unfinished ones (an interrupted run) would hold the node.
    if [[ " ${SLURM_STARTED[*]} " == *" slurmctld:"* ]]; then
        local stale
        stale="$(squeue -h -t PENDING,RUNNING,SUSPENDED -o '%i' | tr '\n' ' ')"
        if [ -n "${stale// /}" ]; then
            slurm_log "cancelling unfinished jobs of earlier runs: $stale"
            # shellcheck disable=SC2086
            scancel $stale || true
        fi
    fi
}

# Submit a trivial batch job and wait for it to complete.
slurm_check_sbatch() {
    local out jobid state i
    out="$(mktemp)"
    jobid="$(sbatch --parsable -p "$SLURM_PARTITION" -t 1 --mem 10 -o "$out" --wrap 'echo sbatch-ok')" \
        || slurm_die "sbatch --wrap failed"
    for i in $(seq 1 60); do
        state="$(squeue -h --states=all -j "$jobid" -o '%T' 2>/dev/null || true)"
        [ "$state" = COMPLETED ] && break
        case "$state" in FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY) break ;; esac
        sleep 1
    done
    [ "$state" = COMPLETED ] && grep -q sbatch-ok "$out" \
        || slurm_die "sbatch --wrap test job $jobid ended as '${state}'; output: $(cat "$out" 2>/dev/null)"
    rm -f "$out"
    slurm_log "sbatch --wrap works (job $jobid COMPLETED)"
}

# 6. Stop, by pid, the daemons this shell started (reverse order).
slurm_stop() {
    local i entry name pid n
    for ((i = ${#SLURM_STARTED[@]} - 1; i >= 0; i--)); do
        entry="${SLURM_STARTED[$i]}"
        name="${entry%%:*}"
        pid="${entry##*:}"
        if _pid_alive "$pid"; then
            kill "$pid" 2>/dev/null || true
            for n in $(seq 1 100); do
                _pid_alive "$pid" || break
                sleep 0.1
            done
            _pid_alive "$pid" && kill -9 "$pid" 2>/dev/null
            slurm_log "stopped $name (pid $pid)"
        fi
    done
    SLURM_STARTED=()
    # A slurm.conf whose slurmctld is down makes every SLURM client call wait for the
    # controller (scontrol ~9 s), and so every snakemake start: the SLURM executor plugin runs
    # `scontrol show config` when it is imported. Remove the file this script wrote, unless a
    # controller it did not start is still running.
    if [ -f "$SLURM_CONF_PATH" ] && grep -qF "$SLURM_MARKER" "$SLURM_CONF_PATH" \
        && ! pgrep -x slurmctld >/dev/null 2>&1; then
        rm -f "$SLURM_CONF_PATH"
        slurm_log "removed $SLURM_CONF_PATH (written by this script)"
    fi
}
