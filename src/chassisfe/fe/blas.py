"""One BLAS thread for a function or a block, through one threadpoolctl controller.

Why one thread: dense factorisations of a few thousand unknowns ran 7-10x *slower* on two
OpenBLAS threads than on one when the other core was busy (0.46 s against 3-5 s for a 3687
Cholesky on the 2-core machine, ``benchmarks/build_speed.py --blas``); one thread costs at
most the second core's share when the machine is idle, and a Dask worker per core must not
take two.

Why one controller: threadpoolctl's ``threadpool_limits`` looks the loaded libraries up anew
on every call (``dl_iterate_phdr`` over the process's libraries, 2 ms here), and the study's
variants entered it a dozen times each. The controller made on first use finds them once
(numpy and scipy bring OpenBLAS at import; a library loaded later would not be limited).
"""

from __future__ import annotations

import functools
from contextlib import contextmanager

from threadpoolctl import ThreadpoolController


@functools.cache
def _controller() -> ThreadpoolController:
    return ThreadpoolController()


@contextmanager
def single_blas_thread():
    """The block on one BLAS thread (then the previous limits again)."""
    with _controller().limit(limits=1, user_api="blas"):
        yield


def one_blas_thread(fn):
    """``fn`` run on one BLAS thread (module docstring)."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with single_blas_thread():
            return fn(*args, **kwargs)
    return wrapper
