"""Stress invariants written beside the raw fields (paper 000 eq. 14: sigma = -P I + s, tension positive)."""
from __future__ import annotations

import numpy as np

_PAIRS = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))  # the 6 stored components xx, yy, zz, xy, xz, yz


def stress_invariants(deviatoric: np.ndarray, pressure: np.ndarray) -> dict[str, np.ndarray]:
    """von Mises stress sqrt(3/2 s:s) [Pa] and largest principal total stress [Pa] of (n, 6) s and (n,) P."""
    n = len(pressure)
    sigma = np.zeros((n, 3, 3))
    for k, (a, b) in enumerate(_PAIRS):
        sigma[:, a, b] = sigma[:, b, a] = deviatoric[:, k]
    s_s = np.einsum("nab,nab->n", sigma, sigma)
    sigma[:, [0, 1, 2], [0, 1, 2]] -= pressure[:, None]
    return {"von_mises_stress": np.sqrt(1.5 * s_s), "max_principal_stress": np.linalg.eigvalsh(sigma)[:, -1]}
