"""The constitutive update step of the time loop (after the rates, before the next dt): each intact solid's law
returns its trial stress to its yield surface (dispatch.return_map), the largest von Mises stress it has
carried is kept (field peak_von_mises_stress), then the failure criteria are checked. A solid inside an
absorbing layer stands for the far field and stays intact (engine.boundaries.absorbing). One fused pass over
the particles."""
from __future__ import annotations

import numpy as np

from engine._jit import inline, parallel_kernel, prange
from engine.boundaries.absorbing import inside_layer
from engine.materials import dispatch, failure
from engine.materials.table import IS_SOLID
from engine.particles.fields import DYNAMIC, GPLANE, KIND, MAT, PEAK_VM, SEFF
from engine.sph.neighbours import BLOCK


@parallel_kernel
def update_material_state_pointwise(real, ints, n, table, layers, time, dt):
    """Return map and failure of every dynamic, non-ghost solid (`layers`: the absorbing layers); returns how
    many failed in this call."""
    newly = 0
    for blk in prange((n + BLOCK - 1) // BLOCK):
        mats = np.empty((3, 3, 3))  # scratch per block, not per particle
        for i in range(blk * BLOCK, min(n, (blk + 1) * BLOCK)):
            if ints[KIND, i] == DYNAMIC and ints[GPLANE, i] < 0:
                newly += update_material_state_at(real, ints, i, table, layers, time, dt, mats)
    return newly


@inline
def update_material_state_at(real, ints, i, table, layers, time, dt, mats):
    """update_material_state_pointwise of dynamic, non-ghost particle i; 1 when it failed in this call, else 0.
    `mats` (3, 3, 3) scratch."""
    mat = ints[MAT, i]
    row = table[mat]
    if row[IS_SOLID] == 0.0:
        return 0
    failed = failure.is_failed(ints, i)
    far_field = inside_layer(real, i, mat, layers)
    if not failed and not far_field:  # failed rock is debris: engine.materials.failure.relieve holds its stress
        dispatch.return_map(real, i, row, dt)
    real[PEAK_VM, i] = max(real[PEAK_VM, i], failure.von_mises_stress(real, i))
    if failed:
        return 0
    real[SEFF, i] = failure.effective_principal_stress(real, i, mats)
    if not far_field and failure.reached(row, real, i):
        failure.fail(real, ints, i, time)
        return 1
    return 0
