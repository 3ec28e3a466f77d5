#!/bin/sh
# kneexo study --slurm on a real single-node Slurm (Debian 12's slurmctld,
# slurmd, slurm-client; AuthType=auth/none): the daemons started here with -D
# in the background, state under the test's temporary folder, stopped by
# their process ids.  A 12-variant study goes through one job array and a
# dependent collect job; its variants, phases and summary tables must equal
# those of the same study run with -j 2.  Skipped (exit 77) when not root or
# without the Slurm packages (scripts/setup.sh installs them).
. "$(dirname "$0")/lib.sh"
if [ "$(id -u)" != 0 ]; then echo "SKIP: the Slurm test needs root to run slurmctld/slurmd"; exit 77; fi
for p in slurmctld slurmd sbatch squeue sinfo sqlite3; do
  command -v $p >/dev/null || { echo "SKIP: $p not installed (scripts/setup.sh)"; exit 77; }
done
S=tests/studies
ST="$TMP/slurm"
mkdir -p "$ST/state" "$ST/spool"
# ports of our own (another test run may use the machine's)
P1=$((20000 + $$ % 20000)); P2=$((P1 + 1))
CPUS=$(nproc)
cat > "$ST/slurm.conf" <<CONF
ClusterName=kxtest
SlurmctldHost=localhost
SlurmctldPort=$P1
SlurmdPort=$P2
SlurmUser=root
SlurmdUser=root
AuthType=auth/none
CredType=cred/none
StateSaveLocation=$ST/state
SlurmdSpoolDir=$ST/spool
SlurmctldPidFile=$ST/ctld.pid
SlurmdPidFile=$ST/d.pid
SlurmctldLogFile=$ST/ctld.log
SlurmdLogFile=$ST/d.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$CPUS State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$ST/slurm.conf"
slurmctld -D -i > "$ST/ctld.out" 2>&1 &
CTLD=$!
slurmd -D -N localhost > "$ST/d.out" 2>&1 &
SD=$!
stop() {
  kill $SD $CTLD 2>/dev/null
  wait $SD $CTLD 2>/dev/null
  rm -rf "$TMP"
}
trap stop EXIT
wait_for() {
  t=$(( $(date +%s) + $1 )); shift
  while ! "$@" >/dev/null 2>&1; do [ "$(date +%s)" -lt "$t" ] || return 1; sleep 0.2; done
}
node_idle() { sinfo -h -o %T 2>/dev/null | grep -q idle; }
if ! wait_for 60 node_idle; then
  bad "the Slurm node never came up: $(tail -5 "$ST/ctld.log" "$ST/d.log" 2>/dev/null)"
  done_tests; exit 1
fi
ok

O="$TMP/sl"
expect_rc 0 "$KX" study $S/twelve.yaml --slurm --out "$O" --time 10 --max-parallel 2
expect_out "submitted job array"
[ -f "$O/slurm/array.sh" ] && [ "$(ls "$O"/slurm/chunk_*.sh | wc -l)" -ge 1 ] && ok || bad "no job scripts"
grep -q ' run ' "$O/slurm/chunk_0.sh" && ok || bad "chunk is not plain kneexo runs"
collected() { [ "$(sqlite3 "$O/study.sqlite" 'select count(*) from runs' 2>/dev/null)" = 12 ] &&
              ! squeue -h 2>/dev/null | grep -q .; }
wait_for 600 collected && ok || bad "the study did not finish through Slurm: $(squeue 2>&1 | tail -3); $(cat "$O"/slurm/collect.log 2>/dev/null | tail -3)"
expect_rc 0 "$KX" study status "$O"
expect_out "12 complete or stopped"
expect_out "collect job .* finished"
[ "$(sqlite3 "$O/study.sqlite" "select count(*) from runs where status = 'complete'")" = 12 ] && ok || bad "not all complete"

L="$TMP/lo"
expect_rc 0 "$KX" study $S/twelve.yaml --out "$L" -j 2 --quiet
for t in "variants" "phases order by variant_id, phase" "summary order by variant_id"; do
  sqlite3 "$O/study.sqlite" "select * from $t" > "$TMP/a"
  sqlite3 "$L/study.sqlite" "select * from $t" > "$TMP/b"
  [ -s "$TMP/a" ] && cmp -s "$TMP/a" "$TMP/b" && ok || bad "table ${t%% *} differs between --slurm and -j 2"
done
done_tests
