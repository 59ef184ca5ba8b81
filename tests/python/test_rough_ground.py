"""Rough ground (grass, gravel): a surface with its plane and its roughness, not nothing; a pose on
it carries the roughness and is rejected as rough_ground above the evaluator's limit."""

import math

import numpy as np
import pytest

import slipnav


@pytest.fixture(scope="module")
def half_rough_field():
    # 6 m × 6 m of points 3 cm apart: level and smooth for x < 0, heights uniform in ±10 cm for x ≥ 0
    # (an RMS of 0.2 / √12 = 5.77 cm about the level plane).
    rng = np.random.default_rng(5)
    xs, ys = np.meshgrid(np.arange(-3, 3, 0.03), np.arange(-3, 3, 0.03))
    x, y = xs.ravel(), ys.ravel()
    z = np.where(x < 0, 0.0, rng.uniform(-0.1, 0.1, x.size))
    return np.c_[x, y, z].astype(np.float32)


def test_rough_ground_is_a_surface_with_its_roughness(half_rough_field):
    seg = slipnav.segment(half_rough_field, up="none")
    rough = [s for s in seg.map.surfaces if s.fit_rms_m > 0.03]
    assert len(rough) == 1
    s = rough[0]
    assert s.fit_rms_m == pytest.approx(0.2 / math.sqrt(12), rel=0.05)
    assert math.degrees(s.inclination_rad) < 0.5
    assert s.boundary[:, 0].min() > -0.2 and s.area_m2 > 0.8 * 18.0  # the rough half
    ev = slipnav.Evaluator(seg.map)
    v = ev.evaluate(1.5, 0.0, 0.3)
    assert v.rejection == "rough_ground" and v.roughness_m == pytest.approx(s.fit_rms_m)
    smooth = ev.evaluate(-1.5, 0.0, 0.3)
    assert smooth.valid and smooth.roughness_m < 0.005
    # Above the limit the pose is evaluated with the rough ground's plane: level, full grip.
    lenient = slipnav.Evaluator(seg.map, max_roughness_m=0.1).evaluate(1.5, 0.0, 0.3)
    assert lenient.valid and lenient.isg > 0.99
    many = ev.evaluate_many([1.5, -1.5], 0.0, 0.3)
    assert [slipnav.REJECTIONS[r] for r in many["rejection"]] == ["rough_ground", "valid"]
    np.testing.assert_allclose(many["roughness_m"], [v.roughness_m, smooth.roughness_m])


def test_without_the_rough_pass_the_ground_is_missing(half_rough_field):
    seg = slipnav.segment(half_rough_field, up="none", config_yaml="surfaces: {rough_max_rms_m: 0}")
    assert all(s.fit_rms_m < 0.03 for s in seg.map.surfaces)
    assert seg.map.surface_at(2.0, 1.0) == -1
