"""Stress invariants of result.h5 against hand values (tension positive, sigma = -P I + s)."""
import numpy as np
import pytest

from engine.analysis.stress import stress_invariants


def test_uniaxial_and_shear():
    # uniaxial tension sigma_xx = 3 MPa: P = -1 MPa, s = (2, -1, -1) MPa -> von Mises 3, max principal 3
    # pure shear tau_xz = 2 MPa under P = 1 MPa: von Mises sqrt(3) tau, max principal tau - P = 1 MPa
    s = np.array([[2e6, -1e6, -1e6, 0, 0, 0], [0, 0, 0, 0, 2e6, 0]], dtype=float)
    p = np.array([-1e6, 1e6])
    out = stress_invariants(s, p)
    assert out["von_mises_stress"] == pytest.approx([3e6, np.sqrt(3) * 2e6], rel=1e-12)
    assert out["max_principal_stress"] == pytest.approx([3e6, 1e6], rel=1e-12)
