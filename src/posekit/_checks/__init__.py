"""Argument coercion and validation shared by every posekit function.

Every public function turns its array arguments into floating NumPy arrays through
:func:`as_real` (or :func:`as_shaped`), so that bad input fails in one place, with one
style of message: the argument's name, what was expected and what was given.

Floating inputs keep their precision (float32 stays float32); integers become float64.

Other array libraries (torch, JAX, CuPy, any array-API array) are validated in two tiers
by the generic path (:func:`posekit.core._generic.generic_in` and
:meth:`posekit.core._generic.GenericOps.refuse`):

- *Static* checks, always and everywhere, traced or not: the dtype (real floating;
  integers become float64; booleans and complex numbers are a ``TypeError``), the
  trailing shape and the options (``ValueError`` / ``TypeError`` as on NumPy).
- *Value* checks (finite entries, "is a rotation", "is a rigid transform", non-zero
  quaternions and axes): on an eager array (torch, eager JAX, array-api-strict, CuPy)
  a failure raises ``ValueError`` with the first offending batch index, as on NumPy.
  Under tracing (``jax.jit``, ``torch.compile``; the values are unknown) the rule is:
  **the outputs of the offending poses are NaN** (every entry of them), the other poses'
  outputs are unaffected, and nothing raises (scipy's array-API mode does the same).
  ``check=False`` skips the rotation test (not the static checks), on every path.

Dask arrays (:mod:`posekit.core._dask`): static checks at once; value checks raise at
compute time, naming the argument, with the batch index counted within the dask chunk.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.floating[Any]]

#: Python and NumPy scalar types that single-pose fast paths accept as they are.
FAST_SCALARS = frozenset({float, int, np.float64})

#: Element types of an object array that are real numbers (an int too large for a float
#: makes NumPy keep a list of them as objects).
_REAL_TYPES = frozenset({int, float, np.float64, np.float32, np.int64, np.int32})

_UNITS = {"rad": 1.0, "deg": math.pi / 180.0}


def shape_str(shape: tuple[int, ...]) -> str:
    return "(" + ", ".join(str(n) for n in shape) + ("," if len(shape) == 1 else "") + ")"


def describe(x: object) -> str:
    """Name the type of ``x`` for an error message."""
    return type(x).__name__


def _all_finite(a: FloatArray) -> bool:
    """Whether every entry is finite: a Python sum for a small array (a NaN or infinity
    makes it non-finite; an overflow to infinity falls through to the exact check)."""
    if a.size <= 16 and math.isfinite(sum(a.ravel().tolist())):
        return True
    return bool(np.isfinite(a).all())


_NDARRAY_HOOKS = tuple(
    getattr(np.ndarray, h) for h in ("__array_ufunc__", "__array_function__", "__array__")
)


def _plain_data(x: NDArray[Any], name: str) -> NDArray[Any]:
    """The plain data of an ndarray subclass, where that is what its values are.

    A masked array is read only with no entry masked; a subclass that redefines NumPy's
    hooks (``__array_ufunc__``, ``__array_function__``, ``__array__``: units, lazy or
    wrapped values) is refused; others (``np.matrix``, ``np.memmap``) are read as their
    data.
    """
    if isinstance(x, np.ma.MaskedArray):
        masked = int(np.count_nonzero(np.ma.getmaskarray(x)))
        if masked:
            raise ValueError(
                f"{name}: expected an array without masked entries, got a masked array with "
                f"{masked} of {x.size} entries masked; fill them first, e.g. "
                f"{name}.filled(0.0), or leave those poses out"
            )
        return np.ma.getdata(x).view(np.ndarray)
    cls = type(x)
    hooks = tuple(getattr(cls, h) for h in ("__array_ufunc__", "__array_function__", "__array__"))
    if hooks != _NDARRAY_HOOKS:
        raise TypeError(
            f"{name}: expected a plain NumPy array, got {describe(x)}, an ndarray subclass "
            "whose values may not be its plain data (units, masks, lazy values); convert "
            "it explicitly first"
        )
    return x.view(np.ndarray)


_SEQUENCES = (list, tuple, float, int)


def is_dask(x: object) -> bool:
    """Whether ``x`` is a ``dask.array.Array`` (tested without importing dask)."""
    t = type(x)
    return t.__name__ == "Array" and t.__module__.split(".")[0] == "dask"


class ForeignArray(TypeError):
    """An array of another library (torch, JAX, CuPy, array-API, Dask) met by an input
    adapter of the NumPy path, which never converts one.

    The NumPy path of a core function runs first and stops here, in the adapter's slow
    branch, so that NumPy arrays and numbers pay no type test per argument; the wrapper
    of the function (:func:`posekit.core._ops.blockwise`) catches it and sends the call
    to that library's path. Where no wrapper catches it (a function without such a path)
    it is the ``TypeError`` its message says.
    """


def _refuse_foreign(x: object, name: str) -> None:
    """Raise :class:`ForeignArray` if ``x`` (not an ndarray, list, tuple or number) is an
    array of another library (the test of :func:`posekit.core._ops.foreign`)."""
    if is_dask(x):
        raise ForeignArray(
            f"{name}: this function does not take a dask array (NumPy would compute it "
            f"whole, eagerly); compute it first: {name}.compute()"
        )
    top = type(x).__module__.partition(".")[0]
    if isinstance(x, np.generic) or not (
        hasattr(x, "__array_namespace__") or top in ("torch", "cupy")
    ):
        return
    raise ForeignArray(
        f"{name}: expected a NumPy array or array_like, got {describe(x)} from {top}, "
        "which this function does not take; convert it to NumPy first"
    )


def as_real(
    x: object, name: str, finite: bool = True, *, convert_foreign: bool = False
) -> FloatArray:
    """Convert ``x`` to a real floating array, finite unless ``finite`` is False.

    ``convert_foreign`` is for functions that only display their input (printing,
    plotting): an array of another library is read through ``np.asarray`` where NumPy
    can read it, instead of raising :class:`ForeignArray`.

    Raises
    ------
    TypeError
        If ``x`` is not made of real numbers (strings, objects, complex, booleans), is
        an ndarray subclass whose values are not its plain data, or is an array of
        another library (:class:`ForeignArray`, which the core functions' wrappers catch
        to take that library's path; a dask array where no lazy path exists).
    ValueError
        If an element is NaN or infinite, or ``x`` is a masked array with masked entries
        (NumPy would read through the mask).
    """
    if type(x) is np.ndarray:
        a = x
    elif isinstance(x, np.ndarray):
        a = _plain_data(x, name)
    else:
        if type(x) not in _SEQUENCES and not (convert_foreign and not is_dask(x)):
            _refuse_foreign(x, name)
        try:
            a = np.asarray(x)
        except (ValueError, TypeError) as exc:
            raise TypeError(
                f"{name}: expected real numbers, got {describe(x)} that NumPy cannot read "
                f"as an array ({exc})"
            ) from None
    kind = a.dtype.kind
    if kind == "f":
        if a.dtype != np.float32 and a.dtype != np.float64:
            a = a.astype(np.float64)
    elif kind in "iu":
        a = a.astype(np.float64)
    elif kind == "O" and a.size and all(type(e) in _REAL_TYPES for e in a.flat):
        # NumPy keeps real numbers as objects only when an integer does not fit a float
        raise ValueError(f"{name}: expected finite numbers, got an integer too large for a float")
    else:
        what = {"b": "booleans", "c": "complex numbers", "U": "strings", "S": "bytes"}.get(
            kind, f"{describe(x)} of dtype {a.dtype}"
        )
        raise TypeError(f"{name}: expected real numbers, got {what}")
    if finite and not _all_finite(a):
        bad = np.argwhere(~np.isfinite(a))
        where = "" if a.ndim == 0 else f" at index {tuple(int(i) for i in bad[0])}"
        raise ValueError(f"{name}: expected finite numbers, got NaN or infinity{where}")
    return a


def as_shaped(
    x: object, name: str, trailing: tuple[int, ...], alt: str = "", finite: bool = True
) -> FloatArray:
    """Convert ``x`` with :func:`as_real` and require the trailing shape ``trailing``.

    ``alt`` names an alternative accepted shape for the message only.
    """
    a = as_real(x, name, finite)
    k = len(trailing)
    if a.shape[a.ndim - k :] != trailing or a.ndim < k:
        expected = "(..., " + ", ".join(str(n) for n in trailing) + ")"
        if alt:
            expected += " or " + alt
        raise ValueError(f"{name}: expected shape {expected}, got shape {shape_str(a.shape)}")
    return a


def as_rotation_part(x: object, name: str) -> FloatArray:
    """The rotation part of a stack of 3x3 rotations or 4x4 transforms, as ``(..., 3, 3)``."""
    a = as_real(x, name)
    if a.ndim >= 2 and a.shape[-2:] == (3, 3):
        return a
    if a.ndim >= 2 and a.shape[-2:] == (4, 4):
        return a[..., :3, :3]
    raise ValueError(
        f"{name}: expected shape (..., 3, 3) or (..., 4, 4), got shape {shape_str(a.shape)}"
    )


def unit_factor(unit: object) -> float:
    """Radians per ``unit``: 1 for ``"rad"``, pi/180 for ``"deg"``."""
    try:
        return _UNITS[unit]  # type: ignore[index]
    except (KeyError, TypeError):
        raise ValueError(f"unit: expected 'rad' or 'deg', got {unit!r}") from None


def choice(value: object, name: str, allowed: tuple[str, ...]) -> str:
    """Require ``value`` to be one of the strings ``allowed``."""
    if isinstance(value, str) and value in allowed:
        return value
    options = ", ".join(repr(a) for a in allowed)
    raise ValueError(f"{name}: expected one of {options}, got {value!r}")


def boolean(value: object, name: str) -> bool:
    """Require ``value`` to be a bool (``True``/``False`` or a NumPy bool), for options such
    as ``check=``: a number or a string is a ``TypeError`` rather than a truthiness guess."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise TypeError(f"{name}: expected True or False, got {value!r}")


def finite_scalar(value: float, name: str) -> float:
    """Return ``float(value)``, raising ``ValueError`` for NaN or infinity."""
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name}: expected a finite number, got {v}")
    return v


def three(
    args: tuple[object, ...], names: tuple[str, str, str], what: str = "angles"
) -> tuple[FloatArray, ...]:
    """Three numbers given as ``f(a, b, c)`` or ``f(angles)``, as three broadcast arrays.

    ``what`` names the three in messages ("angles", "coordinates").

    Raises
    ------
    TypeError
        If the number of positional arguments is neither 1 nor 3.
    ValueError
        If a single argument does not have trailing dimension 3, or the three do not
        broadcast.
    """
    if len(args) == 1:
        a = as_shaped(args[0], "angles", (3,))
        return a[..., 0], a[..., 1], a[..., 2]
    if len(args) == 3:
        arrays = [as_real(v, n) for v, n in zip(args, names, strict=True)]
        try:
            b = np.broadcast_arrays(*arrays)
        except ValueError:
            shapes = ", ".join(
                f"{n} {shape_str(a.shape)}" for n, a in zip(names, arrays, strict=True)
            )
            raise ValueError(f"{', '.join(names)}: shapes do not broadcast: {shapes}") from None
        dtype = np.result_type(*arrays)
        return tuple(x.astype(dtype, copy=False) for x in b)
    raise TypeError(
        f"{', '.join(names)}: expected three {what} ({', '.join(names)}) or one (..., 3) array, "
        f"got {len(args)} positional arguments"
    )


def broadcast_shapes(
    a: tuple[int, ...], b: tuple[int, ...], names: tuple[str, str]
) -> tuple[int, ...]:
    """``np.broadcast_shapes`` with an error that names both arguments."""
    try:
        return np.broadcast_shapes(a, b)
    except ValueError:
        raise ValueError(
            f"{names[0]} and {names[1]}: batch shapes {shape_str(a)} and {shape_str(b)} "
            "do not broadcast"
        ) from None


def raise_where(bad: Any, message: str) -> None:
    """Raise ``ValueError(message)`` if any element of the boolean ``bad`` is true.

    The message gets the batch index of the first offending element.
    """
    if np.any(bad):
        b = np.asarray(bad)
        where = (
            "" if b.ndim == 0 else f" (at batch index {tuple(int(i) for i in np.argwhere(b)[0])})"
        )
        raise ValueError(message + where)


def fast_float(value: object) -> float | None:
    """``float(value)`` for one of :data:`FAST_SCALARS`, else None (see :func:`fast_floats`)."""
    if type(value) in FAST_SCALARS:
        try:
            return float(value)  # type: ignore[arg-type]
        except OverflowError:
            return None
    return None


def fast_floats(values: Any) -> list[float] | None:
    """The Python floats of a sequence of :data:`FAST_SCALARS`, or None.

    The gate of the single-pose fast paths for Python input: None for an element of any
    other type and for an integer too large for a float (``10**400``), so that the caller
    takes its validated path, whose message names the argument, instead of letting
    ``float()`` raise a bare ``OverflowError``.
    """
    try:
        out = [float(x) for x in values if type(x) in FAST_SCALARS]
    except OverflowError:
        return None
    return out if len(out) == len(values) else None


def check_flag(check: object) -> bool:
    """The ``check=`` option of a constructor: a bool (:func:`boolean`)."""
    if check is True or check is False:
        return check
    return boolean(check, "check")


def check_fmt(fmt: object) -> str:
    if not isinstance(fmt, str):
        raise TypeError(f"fmt: expected a format string such as '{{:.4g}}', got {fmt!r}")
    try:
        shows_value = fmt.format(1.0) != fmt.format(2.0)
    except (ValueError, IndexError, KeyError, TypeError, AttributeError) as exc:
        raise ValueError(
            f"fmt: expected a format string such as '{{:.4g}}', got {fmt!r} ({exc})"
        ) from None
    if not shows_value:
        raise ValueError(f"fmt: expected a format string that shows the number, got {fmt!r}")
    return fmt


def check_seq(seq: object) -> str:
    """The ``seq`` option of the Euler functions, a string (parsed by
    :func:`~posekit.core.euler.plan`)."""
    if not isinstance(seq, str):
        raise ValueError(f"seq: expected a string such as 'ZYX' or 'xyz', got {seq!r}")
    return seq


def check_nonempty(shape: tuple[int, ...], axes: tuple[int, ...], name: str, what: str) -> None:
    """Raise ``ValueError`` if the batch ``shape`` is empty along ``axes`` (nothing to
    average), naming ``name`` and the kind of pose ``what``."""
    if any(shape[k] == 0 for k in axes):
        raise ValueError(
            f"{name}: expected at least one {what} to average, got an empty batch of shape {shape}"
        )


def batch_axes(axis: object, ndim: int) -> tuple[int, ...]:
    """The batch axes an average runs over: all ``ndim`` of them for ``axis=None``,
    else ``(axis,)`` normalised; ``TypeError``/``ValueError`` naming ``axis`` otherwise."""
    if axis is None:
        return tuple(range(ndim))
    if not isinstance(axis, (int, np.integer)) or isinstance(axis, bool):
        raise TypeError(f"axis: expected an int or None, got {axis!r}")
    if not -ndim <= axis < ndim:
        raise ValueError(f"axis: expected a batch axis in [{-ndim}, {ndim}), got {axis}")
    return (int(axis) % ndim,)
