#!/bin/sh
# screen.sbatch - `shimmy screen` as a Slurm job array: array task K screens
# shard K of N (N = the number of array tasks), every shard writing its
# entries into one campaign directory on a shared file system. The merge
# runs afterwards as a job that depends on the whole array:
#
#   job=$(sbatch --parsable --export=ALL,MANIFEST=$PWD/campaign.csv,CAMPAIGN=$PWD/out \
#         contrib/slurm/screen.sbatch)
#   sbatch --dependency=afterany:$job --wrap "shimmy screen $PWD/campaign.csv -o $PWD/out --merge"
#
# afterany, not afterok: a shard with a failed entry exits 1, and the merge
# must still run (campaign.csv lists the failed entries with their messages).
# Slurm's MaxArraySize is 1001 by default, so --array=0-1000 at most: a larger
# campaign needs no more tasks, each task's shard simply holds more entries
# (entry i goes to shard i mod N). A task that is lost or timed out leaves no
# half-written entry; submitting the array again screens only what is missing.
#
# Environment (sbatch --export): MANIFEST, CAMPAIGN (required, absolute paths),
# SHIMMY (the binary, default `shimmy` on PATH), SHARDS (default: the array
# size), SCREEN_OPTIONS (more options, e.g. "--report --timeout 900").
#SBATCH --job-name=shimmy-screen
#SBATCH --array=0-63
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --output=shimmy-screen-%A_%a.out
set -eu
: "${MANIFEST:?set MANIFEST (sbatch --export=ALL,MANIFEST=...)}"
: "${CAMPAIGN:?set CAMPAIGN (sbatch --export=ALL,CAMPAIGN=...)}"
: "${SLURM_ARRAY_TASK_ID:?submit as a job array (--array=0-N)}"
SHIMMY=${SHIMMY:-shimmy}
SHARDS=${SHARDS:-$((SLURM_ARRAY_TASK_MAX + 1))}
# shellcheck disable=SC2086 # SCREEN_OPTIONS is a list of options
exec "$SHIMMY" screen "$MANIFEST" -o "$CAMPAIGN" --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" \
    -j "${SLURM_CPUS_PER_TASK:-1}" ${SCREEN_OPTIONS:-}
