"""Bad options name the option; masked arrays and array subclasses are read as data or refused.

The option walker covers every public function of posekit that takes an option named in
``BAD``: a function added later with such an option fails here until it has a valid call
in ``VALID`` (and then it is tested too).
"""

from __future__ import annotations

import inspect
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import posekit as pk
from posekit import SO3, UnitQuaternion

R0 = pk.rotx(0.3) @ pk.roty(-1.1)
T0 = pk.transl(1.0, 2.0, 3.0) @ pk.r2t(R0)
Q0 = pk.r2q(R0)

BAD: dict[str, list[Any]] = {
    "atol": ["x", np.array([1e-6, 1e-6]), np.array(1e-6), [1e-6], True, -1.0, np.nan,
             np.inf, 10**400, -(10**400)],
    "check": ["yes", 1, 0, None, 0.0, np.array([True])],
    "unit": ["grad", "RAD", 1, None, np.array(["rad", "deg"]), ["rad"], np.array("rad")],
    "shape": [(10**30,), (2**40, 2**40), -1, (2, -1), 2.5, "3", (2.0,), None, True],
    "seq": ["XXY", "xyZ", "ZYXZ", "", 3, None, np.array(["ZYX", "XYZ"])],
    "order": ["yxz", "XYZ", None, 1, np.array(["xyz", "zyx"])],
    "fmt": [1, None, "x", "{}{}", "{:d}", "{0[1]}", "{:q}"],
    "orient": ["rpy", None, 1, np.array(["eul", "quat"])],
}  # fmt: skip

#: A valid call (positional arguments, keyword arguments) of each function with an option.
VALID: dict[str, tuple[tuple[Any, ...], dict[str, Any]]] = {
    "angdiff": ((0.1, 0.2), {}),
    "angdist": ((R0, R0), {}),
    "angvec2r": ((0.3, [0.0, 0.0, 1.0]), {}),
    "angvec2tr": ((0.3, [0.0, 0.0, 1.0]), {}),
    "eul2r": ((0.1, 0.2, 0.3), {}),
    "eul2tr": ((0.1, 0.2, 0.3), {}),
    "euler2r": (("ZYX", 0.1, 0.2, 0.3), {}),
    "euler2tr": (("ZYX", 0.1, 0.2, 0.3), {}),
    "ishom": ((T0,), {}),
    "isrot": ((R0,), {}),
    "r2q": ((R0,), {}),
    "rand_q": ((), {"rng": 1}),
    "rand_r": ((), {"rng": 1}),
    "rand_tr": ((), {"rng": 1}),
    "rotx": ((0.3,), {}),
    "roty": ((0.3,), {}),
    "rotz": ((0.3,), {}),
    "rpy2r": ((0.1, 0.2, 0.3), {}),
    "rpy2tr": ((0.1, 0.2, 0.3), {}),
    "tr2angvec": ((R0,), {}),
    "tr2eul": ((R0,), {}),
    "tr2euler": ((R0, "ZYX"), {}),
    "tr2rpy": ((R0,), {}),
    "trlog": ((T0,), {}),
    "trotx": ((0.3,), {}),
    "troty": ((0.3,), {}),
    "trotz": ((0.3,), {}),
    "trprint": ((T0,), {"file": None}),
}


def _functions_with(option: str) -> list[str]:
    names = []
    for name in pk.__all__:
        f = getattr(pk, name)
        if inspect.isfunction(f) and option in inspect.signature(f).parameters:
            names.append(name)
    return names


CASES = [(name, option) for option in BAD for name in _functions_with(option)]


def test_the_walker_finds_the_options() -> None:
    found = {option: _functions_with(option) for option in BAD}
    assert {"r2q", "tr2eul", "tr2rpy", "tr2euler", "tr2angvec", "trlog"} <= set(found["check"])
    assert {"isrot", "ishom", "r2q", "trprint"} <= set(found["atol"])
    assert {"rand_q", "rand_r", "rand_tr"} <= set(found["shape"])
    assert all(found.values())


def _call(name: str, option: str, value: object, fast: bool) -> object:
    args, kwargs = VALID[name]
    f = getattr(pk, name)
    params = []
    for p in inspect.signature(f).parameters.values():
        if p.kind not in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD):
            break
        params.append(p.name)
    if option in params[: len(args)]:  # an option given by position in the valid call
        i = params.index(option)
        args, kwargs = (*args[:i], value, *args[i + 1 :]), dict(kwargs)
    else:
        kwargs = {**kwargs, option: value}
    if not fast and args and isinstance(args[-1], np.ndarray) and args[-1].ndim == 2:
        args = (*args[:-1], np.stack([args[-1]] * 3))  # the batched path
    elif not fast and args and isinstance(args[0], float):
        args = (np.array([args[0]] * 3), *args[1:])
    return f(*args, **kwargs)


@pytest.mark.parametrize(("name", "option"), CASES)
def test_a_bad_option_is_named(name: str, option: str) -> None:
    assert name in VALID, f"add a valid call of {name} to VALID"
    for fast in (True, False):
        for value in BAD[option]:
            with pytest.raises((TypeError, ValueError)) as info:
                _call(name, option, value, fast)
            message = str(info.value)
            assert message.startswith(f"{option}: "), (name, option, value, fast, message)


@pytest.mark.parametrize("name", sorted(VALID))
def test_the_valid_calls_are_valid(name: str) -> None:
    args, kwargs = VALID[name]
    getattr(pk, name)(*args, **kwargs)


def test_three_names_what_the_three_are() -> None:
    with pytest.raises(TypeError, match=r"^x, y, z: expected three coordinates \(x, y, z\)"):
        pk.transl(1, 2)
    with pytest.raises(TypeError, match=r"^roll, pitch, yaw: expected three angles"):
        pk.rpy2r(1, 2)


# -- masked arrays and array subclasses ---------------------------------------------------

#: (call, valid input, name of the argument) for functions reading one array argument.
ARRAY_READERS: dict[str, tuple[Any, np.ndarray, str]] = {
    "tr2eul": (pk.tr2eul, R0, "R"),
    "tr2rpy": (pk.tr2rpy, R0, "R"),
    "tr2angvec": (lambda x: pk.tr2angvec(x)[1], R0, "R"),
    "r2q": (pk.r2q, R0, "R"),
    "trlog": (pk.trlog, T0, "T"),
    "q2r": (pk.q2r, Q0, "q"),
    "qunit": (pk.qunit, Q0, "q"),
    "rotx": (pk.rotx, np.array([0.1, 0.2]), "theta"),
    "trotz": (pk.trotz, np.array([0.1, 0.2]), "theta"),
    "eul2r": (pk.eul2r, np.array([0.1, 0.2, 0.3]), "angles"),
    "transl": (pk.transl, np.array([1.0, 2.0, 3.0]), "t"),
    "skew": (pk.skew, np.array([1.0, 2.0, 3.0]), "v"),
    "trinv": (pk.trinv, T0, "T"),
    "trnorm": (pk.trnorm, R0, "R"),
    "trexp": (pk.trexp, np.array([0.1, 0.2, 0.3]), "x"),
    "SO3": (lambda x: SO3(x).A, R0, "R"),
    "UnitQuaternion": (lambda x: UnitQuaternion(x).A, Q0, "q"),
    "UnitQuaternion-R": (lambda x: UnitQuaternion(x).A, R0, "q"),
}


@pytest.mark.parametrize("name", ARRAY_READERS)
@given(data=st.data())
def test_masked_entries_are_refused(name: str, data: st.DataObject) -> None:
    f, x, arg = ARRAY_READERS[name]
    mask = np.zeros(x.shape, dtype=bool)
    mask[np.unravel_index(data.draw(st.integers(0, x.size - 1)), x.shape)] = True
    m = np.ma.masked_array(x, mask=mask)
    with pytest.raises(ValueError, match=rf"^{arg}: expected an array without masked entries"):
        f(m)
    with pytest.raises(ValueError, match=rf"1 of {x.size} entries masked; .*{arg}\.filled\("):
        f(m)


@pytest.mark.parametrize("name", ARRAY_READERS)
def test_unmasked_arrays_and_matrices_are_read_as_data(name: str) -> None:
    f, x, _ = ARRAY_READERS[name]
    expected = f(x)  # the single-pose fast path, to rounding the batched one's

    def same(y: object) -> None:
        np.testing.assert_allclose(f(y), expected, rtol=0, atol=5e-16)

    same(np.ma.masked_array(x))
    same(np.ma.masked_array(x, mask=np.zeros(x.shape)))
    if x.ndim == 2:
        with pytest.warns(PendingDeprecationWarning, match="matrix subclass"):
            same(np.asmatrix(x))


class _Scaled(np.ndarray):
    """An array subclass whose values are not its data (as units or lazy arrays are)."""

    def __array_ufunc__(self, ufunc: Any, method: str, *inputs: Any, **kwargs: Any) -> Any:
        return NotImplemented


@pytest.mark.parametrize("name", ARRAY_READERS)
def test_subclasses_with_their_own_arithmetic_are_refused(name: str) -> None:
    f, x, arg = ARRAY_READERS[name]
    with pytest.raises(TypeError, match=rf"^{arg}: expected a plain NumPy array, got _Scaled"):
        f(x.view(_Scaled))
