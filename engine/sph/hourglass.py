"""Hourglass (zero-energy mode) control of intact solids: a stiffness on the part of the deformation that
the SPH gradient does not see.

The SPH gradient does not see a field that alternates between neighbouring particles: in a 2 dx zig-zag the
differences to the neighbours on either side cancel in sum_j V_j (f_j - f_i) grad W, so no stress resists
it. Under a strip load on an elastic block (tests/physics/test_half_space.py) such a pattern grows without
bound, even under heavy damping: +-0.22 q rms in sigma_xx after 20 P-wave periods with none of this.
The residual of pair (i, j) is the part of its relative displacement (u = x - X, X the initial position)
that the two particles' displacement gradients H = grad u do not explain, Ganzenmuller's (2015, CMAME 286,
eqs. 17-20) error vector in the current configuration:
  du_ij = u_ij - (H_i + H_j) x_ij / 2.
It vanishes for every homogeneous deformation (rigid rotations included) and, because both ends' gradients
enter, for every quadratic field too (the Taylor terms cancel), so a smooth field feels it only at
O(h^2 grad^3 u); a zig-zag is all residual. The force is a Laplacian (Morris et al. 1997, eq. 8) of it:
  a_i = (zeta G / rho_i) sum_j K_ij du_ij,  K_ij = 2 V_j (x_ij . grad_i W) / (r^2 + 0.01 h^2),
zeta the material's hourglass_damping; the pair's two forces are equal and opposite (du_ji = -du_ij), so
momentum is conserved. H (field displacement_gradient) is integrated at the kick, dH/dt = (I - H) L, from
the corrected velocity gradient L the pair loop wrote (field velocity_gradient): the pair loop only reads
H, so there is no read-write race, and H is at the step's own time level (read one step late, H lags by
dt L and the residual takes dt v_ij, a hidden viscosity zeta G dt / rho: a freely ringing bar lost 7.8 % of
its energy over five transits that way). A wall neighbour takes i's own gradient (one-sided, still exact for
a linear field). For the zig-zag the stiffness gives a frequency of about sqrt(8 zeta) c_S / dx; the
artificial viscosity damps it. Its stored energy, 1/2 zeta G sum V_i V_j K du^2 / 2, is not counted in the
energy totals: zero for smooth fields, small where it acts. Failed particles (debris) take none of it.
"""
from __future__ import annotations

from engine._jit import inline
from engine.particles.fields import DISP_GRAD, POS0

# hg[] slots: sum K (u_ij - H_j x_ij / 2) (3), sum w K x_ij (3) with w = 1/2, or 1 for a wall (H_j = H_i)
FORCE, X_SUM = 0, 3
N_SUMS = 6
ETA2 = 0.01  # the Morris regulariser 0.01 h^2, in units of h^2


@inline
def add_pair(hg, real, i, j, wall_j, vol_j, r2, h, dx, dy, dz, gx, gy, gz):
    """Add pair (i, j) to the sums (x_ij = x_i - x_j, grad_i W given); H_i is applied after the loop."""
    k = 2.0 * vol_j * (dx * gx + dy * gy + dz * gz) / (r2 + ETA2 * h * h)
    rel_x = (dx, dy, dz)
    rel_u = (dx - (real[POS0, i] - real[POS0, j]), dy - (real[POS0 + 1, i] - real[POS0 + 1, j]),
             dz - (real[POS0 + 2, i] - real[POS0 + 2, j]))
    w = 1.0 if wall_j else 0.5
    for a in range(3):
        h_j_x = 0.0
        if not wall_j:
            h_j_x = (real[DISP_GRAD + 3 * a, j] * dx + real[DISP_GRAD + 3 * a + 1, j] * dy
                     + real[DISP_GRAD + 3 * a + 2, j] * dz)
        hg[FORCE + a] += k * (rel_u[a] - 0.5 * h_j_x)
        hg[X_SUM + a] += w * k * rel_x[a]


@inline
def residual_force(real, i, hg, a):
    """Component a of sum_j K_ij du_ij [1/m] once the loop has gathered the sums."""
    return hg[FORCE + a] - (real[DISP_GRAD + 3 * a, i] * hg[X_SUM] + real[DISP_GRAD + 3 * a + 1, i] * hg[X_SUM + 1]
                            + real[DISP_GRAD + 3 * a + 2, i] * hg[X_SUM + 2])
