#!/bin/bash
# A design job on a Slurm cluster (docs/scaling.md): 8 ranks of 4 threads each. Rank 0 owns the
# results store and the outputs in --out (it needs a writable disk; the other ranks never touch
# it); every rank reads the job and its part files itself, so they must be on a file system
# every node sees.
#SBATCH --job-name=fingerforge
#SBATCH --ntasks=8
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=fingerforge-%j.log

set -euo pipefail
JOB=${JOB:-job.yaml}
OUT=${OUT:-out-$SLURM_JOB_ID}

# srun starts the ranks (Open MPI built with Slurm's PMI); mpirun -n $SLURM_NTASKS works too.
srun --mpi=pmix fingerforge design "$JOB" --out "$OUT" --threads "$SLURM_CPUS_PER_TASK" --quiet
