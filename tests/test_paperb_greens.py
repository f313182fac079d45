"""Verification of the closed-form dynamic Green's function of paper B (eqs 14-20)."""

from __future__ import annotations

import numpy as np
import pytest

from brakefiv.paperb import greens

L, RHO_A, EI = 0.068, 2.378, 49.8  # plausible pad (physically consistent variant)
X = np.array([0.0, 0.004, 0.023, 0.034, 0.053, 0.068])
U = np.array([0.0, 0.012, 0.023, 0.053, 0.068])


def _omegas() -> np.ndarray:
    wn = greens.natural_frequencies(greens.free_free_roots(4), L, RHO_A, EI)
    return np.array(
        [2 * np.pi * 40.0, 2 * np.pi * 900.0, 0.5 * wn[0], 1.5 * wn[0], 0.5 * (wn[1] + wn[2]), 3.3 * wn[3]]
    )


def test_free_free_roots():
    bl = greens.free_free_roots(5)
    np.testing.assert_allclose(bl[:3], [4.730, 7.853, 10.996], atol=5e-4)
    assert abs(bl[0] - 4.73004074) < 1e-7
    np.testing.assert_allclose(np.cos(bl) - 1.0 / np.cosh(bl), 0.0, atol=1e-14)


def test_closed_form_equals_modal_sum():
    om = _omegas()
    g = greens.greens(X, U, om, L, RHO_A, EI)
    gm = greens.greens_modal(X, U, om, L, RHO_A, EI, n_flex=10000)
    rel = np.abs(g - gm).max(axis=(1, 2)) / np.abs(gm).max(axis=(1, 2))
    assert rel.max() < 1e-8, rel
    # the modal sum without the rigid-body modes must NOT agree (they matter)
    _, ph = greens.mode_shapes(X, L, 3)
    rigid = np.einsum("mx,mu->xu", ph[:2], greens.mode_shapes(U, L, 3)[1][:2])
    g_wo = gm + rigid[None] / (RHO_A * om[:, None, None] ** 2)
    assert (np.abs(g_wo - g).max(axis=(1, 2)) / np.abs(g).max(axis=(1, 2))).min() > 1e-3


def test_reciprocity():
    om = _omegas()
    g = greens.greens(X, U, om, L, RHO_A, EI)
    gt = np.swapaxes(greens.greens(U, X, om, L, RHO_A, EI), 1, 2)
    np.testing.assert_allclose(g, gt, rtol=1e-10, atol=1e-14 * np.abs(g).max())


@pytest.mark.parametrize("deriv", [2, 3])
def test_free_ends(deriv):
    om = _omegas()
    u = np.array([0.005, 0.023, 0.053, 0.063])
    ends = greens.greens(np.array([0.0, L]), u, om, L, RHO_A, EI, deriv=deriv)
    scale = np.abs(greens.greens(X, u, om, L, RHO_A, EI, deriv=deriv)).max()
    assert np.abs(ends).max() < 1e-10 * scale


def test_continuity_and_unit_shear_jump():
    om = _omegas()
    u = np.array([0.005, 0.023, 0.053])
    eps = 1e-10
    for d in (0, 1, 2):
        up = np.diagonal(greens.greens(u + eps, u, om, L, RHO_A, EI, deriv=d), axis1=1, axis2=2)
        dn = np.diagonal(greens.greens(u - eps, u, om, L, RHO_A, EI, deriv=d), axis1=1, axis2=2)
        scale = np.abs(greens.greens(X, u, om, L, RHO_A, EI, deriv=d)).max()
        assert np.abs(up - dn).max() < 1e-6 * scale, d
    up = np.diagonal(greens.greens(u + eps, u, om, L, RHO_A, EI, deriv=3), axis1=1, axis2=2)
    dn = np.diagonal(greens.greens(u - eps, u, om, L, RHO_A, EI, deriv=3), axis1=1, axis2=2)
    np.testing.assert_allclose(EI * (up - dn), 1.0, atol=1e-6)


def test_beam_equation_away_from_load():
    """EI G'''' = rho A w^2 G for x != u (eq. 15/17 with rho restored)."""
    om = np.array([2 * np.pi * 2000.0])
    q4 = RHO_A * om[0] ** 2 / EI
    x = np.array([0.040, 0.050, 0.060])
    h = 1e-6
    g3p = greens.greens(x + h, [0.02], om, L, RHO_A, EI, deriv=3)[0, :, 0]
    g3m = greens.greens(x - h, [0.02], om, L, RHO_A, EI, deriv=3)[0, :, 0]
    g = greens.greens(x, [0.02], om, L, RHO_A, EI)[0, :, 0]
    np.testing.assert_allclose((g3p - g3m) / (2 * h), q4 * g, rtol=1e-5)


def test_resonance_at_free_free_frequencies():
    wn = greens.natural_frequencies(greens.free_free_roots(2), L, RHO_A, EI)
    near = np.abs(greens.greens([0.0], [0.0], wn * (1 - 1e-7), L, RHO_A, EI)[:, 0, 0])
    off = np.abs(greens.greens([0.0], [0.0], wn * 0.8, L, RHO_A, EI)[:, 0, 0])
    assert np.all(near > 1e5 * off)


def test_paper_coefficients_reproduce_eq14():
    om = 1.5 * greens.natural_frequencies(greens.free_free_roots(1), L, RHO_A, EI)[0]
    x = np.linspace(0, L, 11)
    for u in (0.0, 0.023, L):
        lit = greens.eval_paper_form(x, u, om, L, RHO_A, EI)
        ref = greens.greens(x, [u], [om], L, RHO_A, EI)[0, :, 0]
        np.testing.assert_allclose(lit, ref, rtol=1e-8, atol=1e-12 * np.abs(ref).max())


def test_vectorised_equals_loop():
    om = _omegas()[:3]
    g = greens.greens(X, U, om, L, RHO_A, EI)
    assert g.shape == (3, X.size, U.size)
    for i, w in enumerate(om):
        for j, u in enumerate(U):
            np.testing.assert_allclose(
                g[i, :, j], greens.greens(X, [u], [w], L, RHO_A, EI)[0, :, 0], rtol=1e-12
            )


def test_printed_parameters_small_qL():
    """The printed Table 6 values give qL << 1 in the band: still matches the modal sum."""
    rho_a, ei = 2798 * 0.157, 2.432e9 * 0.049
    om = 2 * np.pi * np.array([50.0, 500.0, 1000.0])
    g = greens.greens(X, U, om, L, rho_a, ei)
    gm = greens.greens_modal(X, U, om, L, rho_a, ei, n_flex=2000)
    assert (np.abs(g - gm).max(axis=(1, 2)) / np.abs(gm).max(axis=(1, 2))).max() < 1e-8
