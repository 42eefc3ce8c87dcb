"""Conformance metrics on images whose differences are known by construction."""

from __future__ import annotations

import math

import numpy as np

from cgpy.tools.compare import compare, diff_image


def image(value: int, h: int = 4, w: int = 5) -> np.ndarray:
    img = np.full((h, w, 4), value, np.uint8)
    img[..., 3] = 255
    return img


def test_identical_images():
    m = compare(image(10), image(10))
    assert m.max_delta == 0 and m.psnr == math.inf and m.within_1 == 1.0 and m.passes()


def test_known_differences():
    a, b = image(100), image(100)
    b[0, 0, 0] = 101  # one level: still within 1
    b[1, 1, 2] = 110  # ten levels
    m = compare(a, b)
    assert m.max_delta == 10
    assert m.share_over_1 == 1 / 20
    assert m.histogram["r"][:2] == [19, 1] and m.histogram["b"][5] == 1
    expected_mse = (1**2 + 10**2) / (20 * 3)
    assert math.isclose(m.psnr, 10 * math.log10(255**2 / expected_mse))
    assert not m.passes()


def test_coverage_mismatches_are_counted_separately():
    a, b = image(0), image(0)
    ca = np.zeros((4, 5), bool)
    cb = np.zeros((4, 5), bool)
    ca[:2] = True
    cb[:2] = True
    cb[2, 0] = True
    b[2, 0] = 255  # differs only where coverage differs
    m = compare(a, b, ca, cb)
    assert (m.covered, m.coverage_mismatches, m.pixels, m.max_delta) == (11, 1, 10, 0)
    heat = diff_image(a, b, ca, cb)
    assert tuple(heat[2, 0, :3]) == (0, 255, 255) and tuple(heat[0, 0, :3]) == (0, 0, 0)
