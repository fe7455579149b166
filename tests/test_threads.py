"""One BLAS thread per process: in `lgp solve` and in each search worker, whatever the core count."""

from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor

from conftest import DOMAINS, SCENES
from threadpoolctl import threadpool_info

from lgp_cli.search.mbts import SearchOptions, _worker_start


def _blas_threads() -> list[int]:
    import numpy  # noqa: F401  (loads its BLAS)
    import scipy.linalg  # noqa: F401

    return [lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"]


def test_a_search_worker_computes_with_one_blas_thread():
    # a fresh interpreter (spawn): BLAS starts with its default, one thread per core, unless told
    env = {k: os.environ.pop(k) for k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS") if k in os.environ}
    try:
        context = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(1, mp_context=context) as plain:
            default = plain.submit(_blas_threads).result()
        with ProcessPoolExecutor(1, mp_context=context, initializer=_worker_start,
                                 initargs=(str(SCENES / "tool_use/problem-01.g"), str(DOMAINS / "tool_use.g"),
                                           SearchOptions())) as worker:
            limited = worker.submit(_blas_threads).result()
    finally:
        os.environ.update(env)
    assert default and limited
    assert limited == [1] * len(limited)
    if os.cpu_count() and os.cpu_count() > 1:  # the default this guards against
        assert max(default) > 1

