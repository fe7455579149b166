"""One BLAS thread per process.

The keyframe levels solve dense systems of 50–200 variables, where OpenBLAS's threads cost more in
hand-over than they gain, and the search runs one worker process per core, whose BLAS threads would
then compete for the same cores. Measured on two-sticks' search (2 cores, 45 s): 221 pose bounds
with one thread against 178–181 with OpenBLAS's default of one per core. One thread also makes the
iterates independent of the machine's core count (a threaded reduction sums in another order).
Process-wide, like `kin.memory.keep_freed_memory`: the entry points opt in, library code does not.
"""

from __future__ import annotations

import os

from threadpoolctl import threadpool_info, threadpool_limits


def one_blas_thread() -> int:
    """Limit numpy's and scipy's BLAS to one thread, and those loaded later (IPOPT's, with cyipopt)
    too; returns how many BLAS libraries are loaded."""
    import scipy.linalg  # noqa: F401  (loads scipy's own BLAS, so that the limit reaches it)

    os.environ["OPENBLAS_NUM_THREADS"] = "1"  # read by an OpenBLAS as it loads
    threadpool_limits(limits=1, user_api="blas")
    return sum(1 for lib in threadpool_info() if lib["user_api"] == "blas")
