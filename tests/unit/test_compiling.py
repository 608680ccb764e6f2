"""CompileWatch sees Numba compile: on_change(True) then (False) around a real compilation with its time
added up, nothing for a call that is already compiled; runs report run.compile_s apart from stepping."""
from __future__ import annotations

import numba

from engine.compiling import CompileWatch


def test_a_compilation_is_reported_once_with_its_time():
    @numba.njit(cache=False)
    def fresh(x):  # a new function: never in any cache
        return x * 2.0 + 1.0

    changes = []
    with CompileWatch(changes.append) as watch:
        assert fresh(1.0) == 3.0
        compiled = watch.compile_s
        assert fresh(2.0) == 5.0  # compiled already: no event
    assert changes == [True, False]
    assert compiled > 0.0 and watch.compile_s == compiled and not watch.compiling


def test_nested_compilations_count_once():
    @numba.njit(cache=False)
    def inner(x):
        return x + 1

    @numba.njit(cache=False)
    def outer(x):
        return inner(x) * 2

    changes = []
    with CompileWatch(changes.append):
        assert outer(1) == 4
    assert changes == [True, False]


def test_outside_the_block_nothing_is_seen():
    @numba.njit(cache=False)
    def later(x):
        return x - 1

    changes = []
    with CompileWatch(changes.append):
        pass
    later(1)
    assert changes == []
