"""The one place Numba options live: cache folder keyed on the engine's source, parallel, fastmath.

Numba's on-disk cache is invalidated only when the defining file changes, not when a constant it reads
from another module does, so the cache folder is keyed on a hash of every engine source file.
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

_ENGINE_DIR = Path(__file__).parent


# Folders (and files) whose source is compiled or read by compiled code.
_COMPILED = ("_jit.py", "errors.py", "particles", "materials", "sph", "boundaries", "integrate", "analysis")


def _source_hash() -> str:
    digest = hashlib.sha1()
    for name in _COMPILED:
        root = _ENGINE_DIR / name
        for path in sorted(root.rglob("*.py")) if root.is_dir() else [root]:
            digest.update(path.read_bytes())
    return digest.hexdigest()[:12]


def _configure_cache() -> None:
    base = os.environ.get("JETSPH_NUMBA_CACHE_ROOT") or os.environ.get("NUMBA_CACHE_DIR")
    base = Path(base) if base else Path.home() / ".cache" / "jetsph" / "numba"
    os.environ["JETSPH_NUMBA_CACHE_ROOT"] = str(base)  # child processes then key the same root
    os.environ["NUMBA_CACHE_DIR"] = str(base / _source_hash())


_configure_cache()

import numba  # noqa: E402  (after NUMBA_CACHE_DIR is set)

# Hot loops: parallel over particles, cached. fastmath is off: kernels check NaN and inf.
parallel_kernel = numba.njit(parallel=True, cache=True, fastmath=False, nogil=True)
# The pair loops, which check no NaN or inf (the time-step reduction does): fastmath measured faster.
pair_kernel = numba.njit(parallel=True, cache=True, fastmath=True, nogil=True)
# Serial helpers inlined into the hot loops.
inline = numba.njit(cache=True, inline="always", fastmath=False, nogil=True)
# Serial drivers (the step loop) that call the parallel kernels.
serial = numba.njit(cache=True, nogil=True)
prange = numba.prange


def thread_count() -> int:
    """Threads the parallel kernels use (NUMBA_NUM_THREADS)."""
    return numba.get_num_threads()
