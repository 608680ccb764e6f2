"""The ghost list: which slot holds a symmetry ghost or periodic image of which particle, in the order they
were made, so that between sorts (engine.sph.neighbours: the skin) every image is refreshed in place from its
source's current state instead of being rebuilt.

Images are made plane by plane over the particles and the earlier planes' images (quarter-model corners,
periodic corners), so a source always comes before its image in the list; refreshing the list's images one
plane index after the other keeps that order.
"""
from __future__ import annotations

from engine._jit import inline, parallel_kernel, prange, serial
from engine.boundaries.periodic import shift_into
from engine.boundaries.symmetry import mirror_into
from engine.particles.fields import GPLANE, KIND, POS, WALL


@serial
def index_ghosts(ints, n_owned, n, order, inverse, sources, ghost_list):
    """After the sort that mixed the images into the particles: ghost_list[0, k] <- the sorted slot of the
    k-th image made (slots [n_owned, n) before that sort, `sources` their sources there), ghost_list[1, k] <-
    its source's sorted slot; `order` is the sort's new -> old slot map, `inverse` (n,) scratch. Returns the
    number of images."""
    for k in range(n):
        inverse[order[k]] = k
    for g in range(n_owned, n):
        ghost_list[0, g - n_owned] = inverse[g]
        ghost_list[1, g - n_owned] = inverse[sources[g]]
    return n - n_owned


@parallel_kernel
def refresh_ghosts(real, ints, ghost_list, count, planes, periodic, walls_only):
    """Rewrite every image (or, `walls_only`, every image of a wall particle: after the wall pass) from its
    source (mirror across its plane, or shift by its period) in list order, one ghost index (plane) at a time so
    that corner images see their refreshed sources."""
    n_planes = planes.axis.size
    for index in range(n_planes + periodic.axis.size):
        for k in prange(count):
            g, src = ghost_list[0, k], ghost_list[1, k]
            if ints[GPLANE, g] != index or (walls_only and ints[KIND, g] != WALL):
                continue
            refresh_image(real, ints, g, src, index, planes, periodic)


@inline
def refresh_image(real, ints, g, src, index, planes, periodic):
    """Rewrite image g (ghost index `index`: a plane's, then a periodic axis's) from its source src."""
    n_planes = planes.axis.size
    if index < n_planes:
        mirror_into(real, ints, src, g, index, planes.axis[index], planes.position[index])
    else:
        p = index - n_planes
        a = periodic.axis[p]
        period = periodic.upper[p] - periodic.lower[p]
        shift = period if real[POS + a, g] > real[POS + a, src] else -period
        shift_into(real, ints, src, g, index, a, shift)
