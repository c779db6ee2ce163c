#!/usr/bin/env bash
# One task of a Slurm job array that runs a batch in shards (docs/batch.md "Scale-out with
# Slurm"): task I of an array of N tasks (--array=0-N-1, step 1) runs
#   acsroute batch ROUTES [BATCH OPTIONS...] --shard I/N --out OUT/shard-I --resume
# with OMP_NUM_THREADS = the task's CPUs (--cpus-per-task, default 1). scripts/slurm/merge.sbatch,
# submitted to run after the array, joins OUT/shard-* into OUT/all with `acsroute merge`.
#
# Usage, from the directory the relative paths are relative to (the jobs start there):
#   jid=$(sbatch --parsable --array=0-7 scripts/slurm/batch-array.sbatch OUT ROUTES --base B [OPTIONS...])
#   sbatch --dependency=afterok:$jid scripts/slurm/merge.sbatch OUT ROUTES --base B
# ACSROUTE in the environment (sbatch passes it on) names the executable; default: acsroute on
# the PATH. --resume makes a requeued or resubmitted task continue its shard; a new run needs a
# new OUT.
#
# The task succeeds when the batch ran to the end (its last line of output, "wrote ...", is
# printed once every output is written), whatever the verdicts: batch exits 1 for an infeasible
# candidate and 2 for an error row, which are results that the merge collects, not failures of
# the task. A run that stopped (bad arguments, a full disk, a kill) fails the task with the
# batch's exit code, so an afterok dependency does not start the merge.
#SBATCH --job-name=acsroute-batch
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=0-N-1 $0 OUT ROUTES [BATCH OPTIONS...]" >&2
  exit 2
fi
out="$1"
routes="$2"
shift 2
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ] || [ -z "${SLURM_ARRAY_TASK_COUNT:-}" ]; then
  echo "batch-array: not a task of a job array: submit with sbatch --array=0-N-1" >&2
  exit 2
fi
# Shard I/N needs the tasks 0..N-1: a gap or a step would leave candidates out.
if [ "${SLURM_ARRAY_TASK_MIN:-0}" -ne 0 ] ||
  [ "${SLURM_ARRAY_TASK_MAX:-}" -ne $((SLURM_ARRAY_TASK_COUNT - 1)) ]; then
  echo "batch-array: the array must be --array=0-N-1 with step 1 (it is" \
    "${SLURM_ARRAY_TASK_MIN}-${SLURM_ARRAY_TASK_MAX}, ${SLURM_ARRAY_TASK_COUNT} tasks)" >&2
  exit 2
fi
acsroute="${ACSROUTE:-acsroute}"
i="$SLURM_ARRAY_TASK_ID"
n="$SLURM_ARRAY_TASK_COUNT"
export OMP_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"

log="$(mktemp)"
trap 'rm -f "$log"' EXIT
set +e
"$acsroute" batch "$routes" "$@" --shard "$i/$n" --out "$out/shard-$i" --resume | tee "$log"
rc=${PIPESTATUS[0]}
set -e
if grep -q '^wrote ' "$log"; then
  echo "batch-array: shard $i/$n complete (acsroute batch exit code $rc: 0 all feasible," \
    "1 some infeasible, 2 some error rows)"
  exit 0
fi
echo "batch-array: shard $i/$n did not complete (acsroute batch exit code $rc)" >&2
exit "$rc"
