"""The process-wide settings the solver's entry points make at start (`lgp solve`, each search
worker, the tests, the optimizer benchmarks): one call, so that none of them computes differently.
Library code never makes them on import.

- The allocator keeps freed memory (`kin.memory.keep_freed_memory`).
- One BLAS thread. The keyframe levels solve dense systems of 50–200 variables, where OpenBLAS's
  threads cost more in hand-over than they gain, and the search runs one worker process per core,
  whose BLAS threads would then compete for the same cores. Measured on two-sticks' search (2 cores,
  45 s): 221 pose bounds with one thread against 178–181 with OpenBLAS's default of one per core. One
  thread also makes the iterates independent of the machine's core count (a threaded reduction sums
  in another order).
"""

from __future__ import annotations

import os

from threadpoolctl import threadpool_limits

from ..kin.memory import keep_freed_memory


def prepare_process() -> None:
    keep_freed_memory()
    one_blas_thread()


def one_blas_thread() -> None:
    """Limit numpy's and scipy's BLAS to one thread, and those loaded later (IPOPT's, with cyipopt) too."""
    import scipy.linalg  # noqa: F401  (loads scipy's own BLAS, so that the limit reaches it)

    os.environ["OPENBLAS_NUM_THREADS"] = "1"  # read by an OpenBLAS as it loads
    threadpool_limits(limits=1, user_api="blas")
