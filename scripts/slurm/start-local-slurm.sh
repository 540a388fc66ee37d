#!/usr/bin/env bash
# A single-node SLURM on this machine (munge, slurmctld and slurmd on localhost), for running the
# study through profiles/slurm and for tests/pipeline/test_slurm.py (`python -m pytest -m slurm`).
#
#   scripts/slurm/start-local-slurm.sh [start]   install (Debian packages) if needed, configure, start
#   scripts/slurm/start-local-slurm.sh status    daemons, node and partition
#   scripts/slurm/start-local-slurm.sh stop      stop slurmd, slurmctld and munged (started here)
#   scripts/slurm/start-local-slurm.sh cleanup   stop, then remove the state, logs and /etc/slurm/slurm.conf
#
# Needs root and apt-get (Debian bookworm ships SLURM 22.05). No systemd: the daemons are started
# directly and found again by their pid files, so `start` is safe to run twice (it starts what is
# not running, restarts the SLURM daemons when the rendered configuration changed, and waits until
# the node is idle). The node gets this machine's CPUs and memory as `slurmd -C` reports them; the
# partition is `compute` (the name in profiles/slurm/profile.yaml). Configuration template:
# scripts/slurm/slurm.conf.in. Environment: CALSTUDY_SLURM_FORCE=1 overwrites an
# /etc/slurm/slurm.conf that this script did not write; CALSTUDY_SLURM_TIMEOUT (seconds, default
# 60) bounds the wait for an idle node.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
TEMPLATE="$HERE/slurm.conf.in"
CONF=/etc/slurm/slurm.conf
SPOOL=/var/lib/slurm/calstudy
MARK="# calstudy single-node SLURM"
MUNGE_PID=/run/munge/munged.pid
TIMEOUT="${CALSTUDY_SLURM_TIMEOUT:-60}"

log() { printf 'start-local-slurm: %s\n' "$*" >&2; }
die() { log "error: $*"; exit 1; }

alive() { # alive PIDFILE: the process named in PIDFILE runs
    [[ -s "$1" ]] && kill -0 "$(cat "$1")" 2>/dev/null
}

stop_pidfile() { # stop_pidfile NAME PIDFILE
    local pid
    if alive "$2"; then
        pid="$(cat "$2")"
        log "stopping $1 (pid $pid)"
        kill "$pid"
        for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
        if kill -0 "$pid" 2>/dev/null; then log "$1 (pid $pid) still runs; sending KILL"; kill -9 "$pid"; fi
    fi
    rm -f "$2"
}

need_root() {
    [[ "$(id -u)" == 0 ]] || die "needs root (installs packages, starts munged, slurmctld and slurmd); run it with sudo"
}

install_packages() {
    local cmd missing=0
    for cmd in munged slurmctld slurmd sbatch squeue sinfo scontrol; do
        command -v "$cmd" >/dev/null 2>&1 || PATH="$PATH:/usr/sbin" command -v "$cmd" >/dev/null 2>&1 || missing=1
    done
    if [[ $missing == 0 ]]; then return; fi
    command -v apt-get >/dev/null 2>&1 || die "SLURM is not installed and there is no apt-get to install it (Debian packages slurm-wlm, munge)"
    log "installing slurm-wlm and munge (apt-get)"
    apt-get update -q
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends slurm-wlm slurmctld slurmd slurm-client munge
}

start_munge() {
    if alive "$MUNGE_PID" && munge -n </dev/null | unmunge >/dev/null 2>&1; then return; fi
    if [[ ! -s /etc/munge/munge.key ]]; then
        log "creating /etc/munge/munge.key"
        /usr/sbin/mungekey --create --keyfile=/etc/munge/munge.key
    fi
    chown munge:munge /etc/munge/munge.key && chmod 0400 /etc/munge/munge.key
    install -d -o munge -g munge -m 0755 /run/munge
    install -d -o munge -g munge -m 0700 /var/lib/munge /var/log/munge
    rm -f "$MUNGE_PID"
    log "starting munged"
    runuser -u munge -- /usr/sbin/munged --force
    for _ in $(seq 1 50); do munge -n </dev/null | unmunge >/dev/null 2>&1 && return; sleep 0.2; done
    die "munged does not answer (munge -n | unmunge); see /var/log/munge/munged.log"
}

render_conf() { # prints the configuration for this machine
    local host cpus mem
    host="$(hostname -s)"
    cpus="$(/usr/sbin/slurmd -C | sed -n 's/.*CPUs=\([0-9]*\).*/\1/p')"
    mem="$(/usr/sbin/slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')"
    [[ -n "$cpus" && -n "$mem" ]] || die "slurmd -C did not report CPUs and RealMemory: $(/usr/sbin/slurmd -C 2>&1)"
    sed -e "s|@HOST@|$host|g" -e "s|@CPUS@|$cpus|g" -e "s|@MEMORY_MB@|$mem|g" -e "s|@SPOOL@|$SPOOL|g" "$TEMPLATE"
}

# write_conf: sets CHANGED=1 when /etc/slurm/slurm.conf was (re)written
write_conf() {
    local new
    new="$(render_conf)"
    CHANGED=0
    if [[ -e "$CONF" ]] && ! head -n 1 "$CONF" | grep -qF "$MARK" && [[ "${CALSTUDY_SLURM_FORCE:-0}" != 1 ]]; then
        die "$CONF exists and was not written by this script (first line is not '$MARK'); move it away or set CALSTUDY_SLURM_FORCE=1"
    fi
    if [[ -e "$CONF" ]] && [[ "$(cat "$CONF")" == "$new" ]]; then return; fi
    install -d -m 0755 /etc/slurm
    printf '%s\n' "$new" >"$CONF"
    chmod 0644 "$CONF"
    CHANGED=1
    log "wrote $CONF"
}

start_slurm() {
    install -d -o slurm -g slurm -m 0755 "$SPOOL" "$SPOOL/slurmctld"
    install -d -o root -g root -m 0755 "$SPOOL/slurmd"
    if [[ $CHANGED == 1 ]]; then
        stop_pidfile slurmd "$SPOOL/slurmd.pid"
        stop_pidfile slurmctld "$SPOOL/slurmctld.pid"
    fi
    if ! alive "$SPOOL/slurmctld.pid"; then
        log "starting slurmctld"
        /usr/sbin/slurmctld
    fi
    for _ in $(seq 1 50); do scontrol ping 2>/dev/null | grep -q 'is UP' && break; sleep 0.2; done
    scontrol ping 2>/dev/null | grep -q 'is UP' || die "slurmctld does not answer (scontrol ping); see $SPOOL/slurmctld.log"
    if ! alive "$SPOOL/slurmd.pid"; then
        log "starting slurmd"
        /usr/sbin/slurmd
    fi
}

wait_idle() {
    local host state t0
    host="$(hostname -s)"
    t0=$SECONDS
    while true; do
        state="$(sinfo -h -N -n "$host" -o %T 2>/dev/null | head -n 1)"
        case "$state" in
            idle | mixed | allocated | completing) log "node $host is $state"; return ;;
            down* | drain* | drained*)
                scontrol update nodename="$host" state=resume 2>/dev/null || true ;;
        esac
        if ((SECONDS - t0 > TIMEOUT)); then
            die "node $host is '${state:-unknown}' after ${TIMEOUT} s; see $SPOOL/slurmd.log and $SPOOL/slurmctld.log"
        fi
        sleep 0.5
    done
}

status() {
    local name file
    for name in munged slurmctld slurmd; do
        case $name in munged) file="$MUNGE_PID" ;; *) file="$SPOOL/$name.pid" ;; esac
        if alive "$file"; then echo "$name: running (pid $(cat "$file"))"; else echo "$name: not running"; fi
    done
    if alive "$SPOOL/slurmctld.pid"; then sinfo -N -o '%N %P %T %c %m'; fi
}

stop() {
    stop_pidfile slurmd "$SPOOL/slurmd.pid"
    stop_pidfile slurmctld "$SPOOL/slurmctld.pid"
    stop_pidfile munged "$MUNGE_PID"
}

case "${1:-start}" in
    start)
        need_root
        install_packages
        start_munge
        write_conf
        start_slurm
        wait_idle
        status
        ;;
    status) status ;;
    stop) need_root; stop ;;
    cleanup)
        need_root
        stop
        rm -rf "$SPOOL"
        if [[ -e "$CONF" ]] && head -n 1 "$CONF" | grep -qF "$MARK"; then rm -f "$CONF"; log "removed $CONF"; fi
        ;;
    -h | --help | help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//' ;;
    *) die "unknown command '$1' (start, status, stop, cleanup)" ;;
esac
