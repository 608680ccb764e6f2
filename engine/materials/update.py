"""The constitutive update step of the time loop (after the rates, before the next dt): each intact solid's law
returns its trial stress to its yield surface (dispatch.return_map), the largest von Mises stress it has
carried is kept (field peak_von_mises_stress), then the failure criteria are checked. A solid inside an
absorbing layer stands for the far field and stays intact (engine.boundaries.absorbing). One fused pass over
the particles."""
from __future__ import annotations

from engine._jit import inline, parallel_kernel, prange
from engine.boundaries.absorbing import inside_layer
from engine.materials import dispatch, failure
from engine.materials.table import IS_SOLID
from engine.particles.fields import DYNAMIC, GPLANE, KIND, MAT, PEAK_VM, SEFF


@parallel_kernel
def update_material_state_pointwise(real, ints, n, table, layers, time, dt):
    """Return map and failure of every dynamic, non-ghost solid (`layers`: the absorbing layers); returns how
    many failed in this call."""
    newly = 0
    for i in prange(n):
        if ints[KIND, i] == DYNAMIC and ints[GPLANE, i] < 0:
            newly += update_material_state_at(real, ints, i, table, layers, time, dt)
    return newly


@inline
def update_material_state_at(real, ints, i, table, layers, time, dt):
    """update_material_state_pointwise of dynamic, non-ghost particle i; 1 when it failed in this call, else 0."""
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
    real[SEFF, i] = failure.effective_principal_stress(real, i)
    if not far_field and failure.reached(row, real, i):
        failure.fail(real, ints, i, time)
        return 1
    return 0
