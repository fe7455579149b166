"""Keep freed numpy buffers in the process heap instead of handing them back to the OS.

Batched kinematics allocates the same few hundred-kilobyte arrays on every evaluation. glibc's default
policy trims the heap top after each free, so every evaluation page-faults its buffers in again: about
570 faults and +1.1 ms per 100-slice Baxter evaluation measured here (0.6 ms -> 1.7 ms). A larger
`M_TOP_PAD` keeps that memory mapped. This is a process-wide setting: the application (the solver's
entry point, a benchmark) opts in once; library code never calls it on import.
"""

from __future__ import annotations

import ctypes
import ctypes.util

_M_TOP_PAD = -2  # glibc mallopt parameter


def keep_freed_memory(pad_bytes: int = 64 << 20) -> bool:
    """Ask glibc to keep `pad_bytes` of freed heap mapped; False where mallopt is unavailable (not glibc)."""
    name = ctypes.util.find_library("c")
    if name is None:
        return False
    try:
        libc = ctypes.CDLL(name)
        return bool(libc.mallopt(_M_TOP_PAD, int(pad_bytes)))
    except (OSError, AttributeError):
        return False
