"""Uniform values as tuples (``BoundUniform.values``) and the GPU runner's packing of them
(``cgpy.runtime.gpu.gl._pack``, the array module): the bytes must be what NumPy's casts gave
(``np.asarray(value, np.float32 / np.int32)``), which the runner wrote before."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from cgpy.ir.nodes import Direction, InterfaceVar, Variability
from cgpy.ir.types import FLOAT, INT
from cgpy.runtime.gpu.gl import _pack, _same_values
from cgpy.runtime.host.params import BoundUniform, flat_values

FLOATS = [0.0, -0.0, 1.0, 0.1, -2.5e-8, 1e-46, 3.4028234663852886e38, 3.5e38, -1e300, 1e300,
          float("inf"), float("-inf"), float("nan"), 123456789.123, 5e-324]  # fmt: skip
INTS = [0, 1, -1, 2**31 - 1, -(2**31), 2**31, 2**32 + 5, -(2**33) - 7, 2**63 - 1]
INT_FLOATS = [0.0, 2.9, -2.9, 1e10, -1e10, 2.0**31, -(2.0**31), float("nan"), float("inf")]


def _numpy(values: list, dtype: type) -> bytes:
    """What the runner wrote before: the bound float64 array cast to ``dtype``."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # overflow/invalid casts, as before
        return np.asarray(np.asarray(values, np.float64), dtype=dtype).tobytes()


def test_floats_pack_as_numpys_float32() -> None:
    assert _pack(tuple(FLOATS), integer=False) == _numpy(FLOATS, np.float32)


def test_ints_pack_as_numpys_int32() -> None:
    # int64 values (what the binding makes of int and bool uniforms) wrap
    assert _pack(tuple(INTS), integer=True) == np.asarray(INTS, np.int64).astype(np.int32).tobytes()
    # floats in an int uniform (a state semantic on an int) truncate; INT_MIN where x86 leaves it
    assert _pack(tuple(INT_FLOATS), integer=True) == _numpy(INT_FLOATS, np.int32)


def test_same_values_is_array_equal() -> None:
    nan = float("nan")
    for a, b in [((1.0, 2.0), (1.0, 2.0)), ((1,), (1.0,)), ((nan,), (nan,)), ((1.0,), (1.0, 2.0)),
                 ((0.0,), (-0.0,)), ((), ())]:  # fmt: skip
        assert _same_values(a, b) == (len(a) == len(b) and np.array_equal(a, b)), (a, b)


def _var(t: object) -> InterfaceVar:
    return InterfaceVar("u", t, Direction.IN, Variability.UNIFORM, None, None, None)  # type: ignore


def test_a_bound_uniforms_value_and_values_agree() -> None:
    ints = BoundUniform(0, _var(INT), (3, -4), "user")
    assert ints.value.dtype == np.int64 and ints.value.tolist() == [3, -4]
    assert ints.value is ints.value  # made once
    floats = BoundUniform(1, _var(FLOAT), (0.5,), "default")
    assert floats.value.dtype == np.float64 and floats.values == (0.5,)
    empty = BoundUniform(0, _var(FLOAT), (), "default")
    assert empty.value.dtype == np.float64 and empty.value.shape == (0,)
    given = np.array([1.0, 2.0])
    given.setflags(write=False)
    floats.value = given  # an array given is kept as it is (the chain runner's read-only ones)
    assert floats.value is given and floats.given is given and floats.values == (1.0, 2.0)
    floats.value = (7.0,)
    assert floats.given is None and floats.value.tolist() == [7.0]
    assert "value=(7.0,)" in repr(floats)


@pytest.mark.parametrize(
    "value, flat",
    [(1, (1.0,)), (True, (1.0,)), ([[1, 2], [3, 4]], (1.0, 2.0, 3.0, 4.0)), ((0.5,), (0.5,)),
     (np.arange(4.0).reshape(2, 2), (0.0, 1.0, 2.0, 3.0)), (np.float32(0.25), (0.25,))],
)  # fmt: skip
def test_flat_values_flattens_what_numpy_flattened(value: object, flat: tuple) -> None:
    assert flat_values(value) == flat
    assert flat == tuple(np.asarray(value, dtype=np.float64).ravel().tolist())
