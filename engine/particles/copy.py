"""Copying one particle's slot into another (images, nozzle refills)."""
from __future__ import annotations

from engine._jit import inline


@inline
def copy_particle(real, ints, src, dst):
    """Every field of slot src into slot dst (row by row: no temporary, which a GPU would take from its heap)."""
    for row in range(real.shape[0]):
        real[row, dst] = real[row, src]
    for row in range(ints.shape[0]):
        ints[row, dst] = ints[row, src]
