"""Checks of the faster full-model kernels (issue 5, acceptance 8) against outside values.

The small-angle sine/cosine of the contact element against libm (numpy); Kalker's coefficient
on one denominator against the textbook Lagrange parabola through the table's ν columns;
FASTSIM's strips marched four at a time, with a strip count that leaves a remainder, against
Kalker's linear theory and the full-slip limit μN; and the right-hand side, which lets the
contact element write into its output vector, against the element's own checked wrapper.
"""

import math

import numpy as np
import pytest

from railregen.config.scenario import scenario_from_dict
from railregen.contact.creep import creep_forces
from railregen.contact.kalker import NODES, VALUES, kalker_coefficients
from railregen.vehicle import full
from railregen.vehicle import wheel_rail as wr
from railregen.vehicle.full_run import build_full_system

A, B, N, MU, G, NU = 6e-3, 4e-3, 70e3, 0.3, 8.0e10, 0.28
MAT = {"mu": MU, "shear_modulus": G, "poisson_ratio": NU}


@pytest.mark.parametrize("x", [0.0, 1e-9, -3e-5, 4.9e-4, -2.5e-3, 0.0099999, 0.01, -0.0100001,
                               0.03, -0.4, 1.2])
def test_sincos_matches_libm(x):
    s, c = wr.sincos_nb(x)
    assert s == pytest.approx(math.sin(x), rel=3e-16, abs=1e-300)
    assert c == pytest.approx(math.cos(x), rel=3e-16)


@pytest.mark.parametrize("nu", [0.0, 0.1, 0.28, 0.37, 0.5])
@pytest.mark.parametrize("node", [0, 4, 9, 13, 18])
def test_kalker_coefficient_at_a_node_is_the_lagrange_parabola_in_one_over_c(nu, node):
    """At a table node the ellipticity cubic gives the table entry, and the ν rule is the
    parabola in 1/C through ν = 0, 0.25, 0.5 (CONTACT ``linrol``), here by numpy.polyfit."""
    c = kalker_coefficients(math.exp(NODES[node]), nu)
    for k, got in enumerate((c.c11, c.c22, c.c23, c.c33)):
        poly = np.polyfit([0.0, 0.25, 0.5], 1.0 / VALUES[k, node, :], 2)
        assert got == pytest.approx(1.0 / np.polyval(poly, nu), rel=1e-12)


@pytest.mark.parametrize("mesh", [(20, 18), (16, 7), (12, 3)])
def test_fastsim_with_a_strip_remainder_reaches_kalker_and_mu_n(mesh):
    """Strip counts not divisible by four march the last strips one by one. Small creepage:
    Kalker's linear F_x, F_y to the strip (midpoint) rule's error, +0.13 % at 20 strips
    (docs/contact.md) growing as 1/n_y² (+1.1 % at 7, +5.8 % at 3; the x direction is exact
    in the linear limit); full slip: |F| = μN exactly (the pressure is normalised on the
    mesh)."""
    lin = creep_forces("kalker-linear", 1e-6, 1e-6, 0.0, A, B, N, **MAT)
    fs = creep_forces("fastsim", 1e-6, 1e-6, 0.0, A, B, N, **MAT, mesh=mesh)
    err = 0.0013 * (20 / mesh[1]) ** 2
    for got, ref in ((fs.fx, lin.fx), (fs.fy, lin.fy)):
        assert got / ref - 1.0 == pytest.approx(err, rel=0.25)
    slip = creep_forces("fastsim", 0.5, -0.3, 0.0, A, B, N, **MAT, mesh=mesh)
    assert math.hypot(slip.fx, slip.fy) == pytest.approx(MU * N, rel=1e-12)
    assert slip.adhesion == 0.0


@pytest.fixture(scope="module")
def system():
    sc = scenario_from_dict({"model": "full", "curve": "straight", "irregularity_scale": 0.0,
                             "creep_law": "shen-hedrick-elkins", "length": 60.0})
    return build_full_system(sc)


def _perturbed(sysd, dy, dyaw, dyd):
    z = sysd["z0"].copy()
    nq = full.NDOF
    for j in range(4):
        w = 15 + 5 * j
        z[w] += dy * (1 + 0.3 * j)           # lateral shift
        z[w + 3] += dyaw * (1 - 0.5 * j)     # yaw
        z[nq + w] += dyd                     # lateral velocity
    return z


def test_rhs_contact_outputs_are_the_elements(system):
    """The contact block and the wheelset forces of the right-hand side's output vector equal
    :func:`wheel_rail.contact_forces` at each wheelset's state, for two states in turn (the
    work arrays the right-hand side keeps in ``args`` carry nothing from one call over)."""
    sysd = system
    lay = sysd["layout"]
    c0, nc = lay["contact"]
    f0, nf = lay["wheelset_force"]
    cargs = sysd["args"][21]
    nq = full.NDOF
    results = []
    for dy, dyaw, dyd in ((1e-3, 1e-3, 0.02), (-2e-3, -2e-3, -0.05), (1e-3, 1e-3, 0.02)):
        z = _perturbed(sysd, dy, dyaw, dyd)
        dz = np.zeros(z.size)
        y = np.zeros(sysd["ny"])
        sysd["eval"](0.5, z, sysd["args"], dz, y)
        contact = y[c0:c0 + nc].reshape(4, wr.N_POINTS, wr.N_CONTACT_OUT)
        forces = y[f0:f0 + nf].reshape(4, 6)
        for j in range(4):
            w = 15 + 5 * j
            ref = wr.contact_forces(cargs, sysd["speed"], y=z[w],
                                    z=z[w + 1] - sysd["z_static"][j], roll=z[w + 2],
                                    yaw=z[w + 3], yd=z[nq + w], zd=z[nq + w + 1],
                                    rolld=z[nq + w + 2], yawd=z[nq + w + 3],
                                    spin_dev=z[nq + w + 4])
            np.testing.assert_allclose(forces[j], ref["forces"], rtol=1e-12, atol=1e-9)
            for k, name in enumerate(wr.CONTACT_OUTPUTS):
                np.testing.assert_allclose(contact[j, :, k], ref[name], rtol=1e-12,
                                           atol=1e-15)
        assert np.all(contact[:, :2, 0].sum(axis=1) > 1e5)   # every wheelset in contact
        results.append((dz.copy(), y.copy()))
    np.testing.assert_array_equal(results[2][0], results[0][0])
    np.testing.assert_array_equal(results[2][1], results[0][1])
    assert not np.allclose(results[1][1][c0:c0 + nc], results[0][1][c0:c0 + nc])
