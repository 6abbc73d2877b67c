"""Wake model: Eq. 3.16-3.17 with the readings of docs/model-choices.md D1-D4."""
import math

import numpy as np
import pytest

from fflight_ros.models.wake import circulation, in_vortex_core, increments, influence, influence_quadrature, wake_loads

CL = 0.64842  # C_L^j = C_L^k of the reference evaluation below

# an independent evaluation of Eqs. 3.16-3.17 (readings D1-D4): eta, zeta, dCD, dCL, dCY, dCl, dCm, dCn
TABLE = [
    (0.7854, 0.0, -0.020082, 0.152831, -0.005638, 0.030405, -0.026201, 0.006705),
    (0.90, 0.0, -0.010937, 0.083235, -0.003464, 0.013347, -0.018076, 0.003419),
    (1.00, 0.0, -0.007417, 0.056450, -0.002400, 0.007427, -0.013869, 0.002130),
    (1.10, 0.0, -0.005533, 0.042112, -0.001735, 0.004762, -0.011038, 0.001460),
    (1.25, 0.0, -0.003907, 0.029731, -0.001133, 0.002809, -0.008224, 0.000914),
    (1.50, 0.0, -0.002496, 0.018998, -0.000627, 0.001426, -0.005496, 0.000489),
    (2.00, 0.0, -0.001306, 0.009940, -0.000252, 0.000536, -0.002981, 0.000192),
    (3.00, 0.0, -0.000554, 0.004216, -0.000072, 0.000148, -0.001292, 0.000054),
    (1.00, -0.50, -0.001666, 0.012677, -0.003913, -0.000690, -0.004874, 0.001791),
    (1.00, -0.25, -0.004512, 0.034337, -0.004116, 0.002441, -0.010410, 0.002300),
    (1.00, -0.10, -0.006729, 0.051213, -0.003398, 0.006115, -0.013219, 0.002437),
    (1.00, 0.10, -0.006729, 0.051213, -0.001030, 0.006115, -0.013219, 0.001298),
    (1.00, 0.25, -0.004512, 0.034337, 0.001280, 0.002441, -0.010410, -0.000295),
    (1.00, 0.50, -0.001666, 0.012677, 0.003827, -0.000690, -0.004874, -0.001930),
    (-1.00, 0.0, -0.007417, 0.056450, 0.002400, -0.007427, -0.013869, -0.002130),
]


def _sig4(a, b):
    """Equal to 4 significant figures (the table prints 4 to 6 digits)."""
    return abs(a - b) <= 0.5e-3 * abs(b) + 1e-6


@pytest.mark.parametrize("row", TABLE)
def test_reference_increments(models, row):
    eta, zeta, *ref = row
    inc = increments(wake_loads(eta, zeta, CL, models.wake_geometry), CL)
    got = (inc.dCD, inc.dCL, inc.dCY, inc.dCl, inc.dCm, inc.dCn)
    for name, g, r in zip(("dCD", "dCL", "dCY", "dCl", "dCm", "dCn"), got, ref):
        assert _sig4(g, r), (name, g, r)


def test_closed_forms_equal_quadrature(models):
    geo = models.wake_geometry
    for eta in (-2.0, -0.9, 0.5, 0.7854, 1.0, 1.3, 2.5, 4.0):
        for zeta in (-0.8, -0.2, 0.0, 0.15, 0.6):
            a, b = influence(eta, zeta, geo), influence_quadrature(eta, zeta, geo)
            assert np.max(np.abs(np.subtract(a, b))) < 1e-6, (eta, zeta, a, b)


def test_symmetries(models):
    geo = models.wake_geometry
    for eta, zeta in ((1.2, 0.3), (0.9, -0.4)):
        f, g, h = influence(eta, zeta, geo), influence(-eta, zeta, geo), influence(eta, -zeta, geo)
        assert f.sigma_jk == pytest.approx(g.sigma_jk) and f.sigma_jk == pytest.approx(h.sigma_jk)
        assert f.tau_jk == pytest.approx(-g.tau_jk) and f.tau_jk == pytest.approx(h.tau_jk)
        assert f.sigma_jkf == pytest.approx(-g.sigma_jkf)


def test_sigma_minimum_and_far_field(models):
    geo = models.wake_geometry
    etas = np.linspace(0.6, 1.0, 4001)
    s = [influence(e, 0.0, geo).sigma_jk for e in etas]
    i = int(np.argmin(s))
    assert abs(etas[i] - 0.787) < 0.002 and abs(s[i] + 5.15) < 0.01  # the same evaluation; thesis: 0.78 (L854)
    assert abs(influence(200.0, 0.0, geo).sigma_jk) < 1e-4  # the restored square: decays far out


def test_core_and_circulation(models):
    geo = models.wake_geometry
    assert in_vortex_core(math.pi / 8, 0.0, geo) and not in_vortex_core(1.0, 0.0, geo)
    assert circulation(236.0, 59.7, CL, 6.95) == pytest.approx(836.8, abs=0.5)  # 2 V b C_L / (pi AR), by hand
