"""The shared base of the pose classes: one read-only array with leading batch dimensions.

Glossary
--------
batch shape
    The leading dimensions of the wrapped array, ``obj.shape``: ``()`` for a single pose,
    ``(N,)`` for N poses, any ``(N, M, ...)``. The trailing dimensions are the
    representation's: ``(3, 3)`` (SO3), ``(4, 4)`` (SE3), ``(4,)`` (quaternions).
immutability
    The wrapped array is read-only and never a view of a caller's writable array; the
    classes have ``__slots__`` and no setters. Operations build new objects through ``_wrap``, which
    takes ownership of a freshly computed array without validating it again.
array libraries
    The wrapped array may be any library's (torch, JAX, CuPy, any array-API array); every
    operation then returns that library's arrays, through the core's generic path.
    Immutability there: JAX arrays are immutable and held as given; a torch tensor is
    cloned at construction (``clone`` is differentiable, so ``requires_grad`` tensors keep
    their graph and gradients flow back to the caller's tensor) and other arrays are
    copied, so an object never shares memory with its caller. Torch and array-API arrays
    cannot be made read-only: ``obj.A`` is the held array, and writing into it in place is
    not supported. Under ``jax.jit`` and ``torch.compile`` the constructors' value checks
    follow the core's rule (:mod:`posekit._checks`): NaN in the offending poses.
JAX pytrees
    Every class is a JAX pytree (one leaf, the array), registered when JAX is imported,
    before or after posekit (an import hook, :class:`_JaxImport`, waits for it; posekit
    never imports JAX itself), so objects pass through ``jax.jit``, ``jax.vmap`` and
    ``jax.grad`` whatever arrays they hold; :func:`register_pytrees` registers them
    explicitly.
no maths here
    A method validates its arguments, calls a function of :mod:`posekit.core` and wraps
    the result. Composition is the core's convention itself, the matrix product ``A @ B``.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable, Iterator
from typing import Any, ClassVar, TypeVar

import numpy as np

from .._checks import FloatArray, describe, finite_scalar, shape_str
from .._checks.poses import close_atol
from ..core._ops import eager_foreign, eager_other, tracing
from ..core.random import batch_shape
from ..printing import SupportsWrite

_B = TypeVar("_B", bound="Batched")

_new = object.__new__
_ND = np.ndarray
_HTML_ESCAPES = str.maketrans({"&": "&amp;", "<": "&lt;", ">": "&gt;"})


def _rebuild(cls: type[_B], data: FloatArray) -> _B:
    """Unpickle: wrap the pickled array (already a private copy)."""
    return cls._wrap(data)


def _nested(x: list[Any], indent: int) -> str:
    """Nested lists of floats as text that reads back exactly, one innermost row a line."""
    if not x or not isinstance(x[0], list):
        return "[" + ", ".join(repr(v) for v in x) + "]"
    sep = ",\n" + " " * (indent + 1)
    return "[" + sep.join(_nested(e, indent + 1) for e in x) + "]"


def scipy_rotation() -> Any:
    """``scipy.spatial.transform.Rotation``, imported on first use."""
    from scipy.spatial.transform import Rotation  # type: ignore[import-untyped]

    return Rotation


def is_scipy_rotation(x: object) -> bool:
    """Whether ``x`` is a ``scipy.spatial.transform.Rotation`` (scipy imported only if so)."""
    t = type(x)
    if t.__name__ != "Rotation" or not t.__module__.startswith("scipy.spatial"):
        return False
    return isinstance(x, scipy_rotation())


def owned_copy(a: FloatArray, source: object) -> FloatArray:
    """``a`` as an array the caller may keep: copied unless it is certainly a private one.

    ``a`` came from ``source`` through :func:`posekit._checks.as_real`, which returns the
    input itself, a view of it, an array that shares the buffer of an object with
    ``__array__`` or of a memoryview, or (for lists and integer arrays) a new array. Only
    two are kept without a copy: what NumPy built from a Python list or tuple, and what
    ``as_real`` converted from an ndarray of another dtype. Everything else is copied, so
    an object never shares memory with its caller and never changes the caller's flags.
    """
    t = type(source)
    if t is list or t is tuple:
        return a
    if t is np.ndarray and a is not source and a.base is None:
        return a
    return a.copy()


def stacked(x: object, cls: type[Batched]) -> object:
    """A list or tuple of ``cls`` objects (and arrays) as one new array; else ``x`` itself.

    ``SE3([T1, T2])`` with SE3 objects, as the toolbox builds a batch from a list.
    """
    if (type(x) is list or type(x) is tuple) and any(isinstance(e, Batched) for e in x):
        parts = []
        for k, e in enumerate(x):
            if isinstance(e, Batched) and not isinstance(e, cls):
                raise TypeError(
                    f"{cls.__name__}: expected a list of {cls.__name__} objects or arrays, "
                    f"got {describe(e)} at index {k}"
                )
            parts.append(e._data if isinstance(e, cls) else e)
        if (xp := eager_other(*parts)) is not None:
            return xp.stack([xp.asarray(p) for p in parts])
        try:
            return np.array(parts)
        except ValueError:
            raise ValueError(
                f"{cls.__name__}: the items of the list do not have one shape"
            ) from None
    return x


def real_scalar(value: object, name: str) -> float:
    """:func:`~posekit._checks.finite_scalar`, with an integer too large for a float a
    ``ValueError`` that names ``name`` (as :func:`~posekit._checks.as_real` does)."""
    try:
        return finite_scalar(value, name)  # type: ignore[arg-type]
    except OverflowError:
        raise ValueError(
            f"{name}: expected a finite number, got an integer too large for a float"
        ) from None


# -- arrays of other libraries ------------------------------------------------------------

#: Every class derived from :class:`Batched`, for :func:`register_pytrees`.
_CLASSES: list[type[Batched]] = []
_PYTREES: dict[str, bool] = {"done": False}


def _library_of(a: object) -> str:
    top = type(a).__module__.split(".")[0]
    return "jax" if top == "jaxlib" else top


def own(a: Any) -> Any:
    """A non-NumPy array ``a`` as an array the object may keep: JAX arrays as they are
    (immutable), torch tensors cloned (differentiable: the graph is kept), others copied."""
    lib = _library_of(a)
    if lib == "jax":
        return a
    if lib == "torch":
        return a.clone()
    return eager_foreign((a,)).asarray(a, copy=True)


def like(x: object, ref: Any) -> Any:
    """``x`` (a NumPy array or number) as an array of ``ref``'s library, dtype and device;
    ``x`` itself when it already is a non-NumPy array or a Python number."""
    if type(x) is not _ND:
        return x
    from array_api_compat import device

    return eager_foreign((ref,)).asarray(x, dtype=ref.dtype, device=device(ref))


def made_like(a: FloatArray, ref: object) -> Any:
    """The new NumPy array ``a`` in the library, dtype and device of ``ref`` (an array of
    real floating dtype, or a pose object, whose array is taken); ``a`` for None.

    Raises ``TypeError`` naming ``like`` for anything else."""
    if ref is None:
        return a
    if isinstance(ref, Batched):
        ref = ref._data
    kind = getattr(ref, "dtype", None)
    if type(ref) is _ND and np.issubdtype(kind, np.floating):
        return a.astype(kind, copy=False)
    xp = eager_foreign((ref,)) if type(ref) is not _ND and hasattr(ref, "shape") else None
    if xp is None or not xp.isdtype(kind, "real floating"):
        got = describe(ref) + ("" if kind is None else f" of dtype {kind}")
        raise TypeError(f"like: expected an array of real floating dtype, got {got}")
    return like(a, ref)


def host(a: Any) -> FloatArray | None:
    """The values of ``a`` as a NumPy array, for text; None when they are unknown (traced)."""
    if type(a) is _ND:
        return a
    if tracing(a):
        return None
    lib = _library_of(a)
    if lib == "torch":
        return np.asarray(a.detach().cpu().numpy())
    if lib == "cupy":
        return np.asarray(a.get())
    try:
        out: Any = np.from_dlpack(a)
    except (TypeError, ValueError, RuntimeError, BufferError, AttributeError):
        out = np.asarray(a)
    return out


def seen(a: object) -> None:
    """Note a non-NumPy array being wrapped: registers the pytrees once JAX is imported."""
    if not _PYTREES["done"] and "jax" in sys.modules:
        register_pytrees()


def _register(tree_util: Any, cls: type[Batched]) -> None:
    def flatten(obj: Batched) -> tuple[tuple[Any], None]:
        return (obj._data,), None

    def unflatten(aux: None, children: Any) -> Batched:
        (data,) = children
        if type(data) is _ND:
            data = data.view()
            data.setflags(write=False)
        obj = _new(cls)
        obj._data = data
        return obj

    tree_util.register_pytree_node(cls, flatten, unflatten)


def _tree_util() -> Any:
    import importlib

    return importlib.import_module("jax.tree_util")


def register_pytrees() -> None:
    """Register every pose class as a JAX pytree (once; imports ``jax.tree_util``).

    Called automatically: at the definition of the classes when JAX was imported before
    posekit, else as soon as ``import jax`` has run (an import hook), and the first time
    a non-NumPy array is wrapped while JAX is imported (should the hook have been removed
    from ``sys.meta_path``).

    Examples
    --------
    >>> import posekit._pose as pose
    >>> pose.register_pytrees() if "jax" in __import__("sys").modules else None
    """
    if _PYTREES["done"]:
        return
    tree_util = _tree_util()
    _PYTREES["done"] = True
    _unhook()
    for cls in _CLASSES:
        _register(tree_util, cls)


class _JaxImport:
    """A one-shot import hook: when ``jax`` is imported after posekit, the pytrees are
    registered as soon as its module has run, so objects built from NumPy arrays (before
    or after that import) pass through JAX transforms. Costs one call per later import of
    a top-level module until then, and nothing on any pose operation."""

    def find_spec(self, name: str, path: Any = None, target: Any = None) -> Any:
        if name != "jax":
            return None
        import importlib.util

        _unhook()  # before the lookup below, which runs the finders again
        spec = importlib.util.find_spec(name)
        loader = getattr(spec, "loader", None)
        run = getattr(loader, "exec_module", None)
        if run is None:
            return spec

        def exec_module(module: Any) -> None:
            run(module)
            register_pytrees()

        loader.exec_module = exec_module  # type: ignore[union-attr]
        return spec


_HOOK = _JaxImport()


def _unhook() -> None:
    if _HOOK in sys.meta_path:
        sys.meta_path.remove(_HOOK)


if "jax" not in sys.modules:  # else the classes register as they are defined
    sys.meta_path.insert(0, _HOOK)


def batch_broadcast(a: Any, b: Any, k: int, what: str, sa: Any, sb: Any) -> None:
    """Raise ``ValueError`` (``what``: batch shapes ... do not broadcast) unless the batch
    shapes of ``a`` and ``b`` (``k`` trailing dimensions) broadcast."""
    try:
        np.broadcast_shapes(tuple(a.shape[: a.ndim - k]), tuple(b.shape[: b.ndim - k]))
    except ValueError:
        raise ValueError(
            f"{what}: batch shapes {shape_str(sa)} and {shape_str(sb)} do not broadcast"
        ) from None


def _joined(xp: Any, objs: list[Any], k: int) -> Any:
    """The arrays of ``objs`` joined along the first batch axis (a single one as one)."""
    parts = [p._data if p._data.ndim > k else xp.expand_dims(p._data, axis=0) for p in objs]
    try:
        return xp.concat(parts, axis=0)
    except (ValueError, TypeError, RuntimeError):
        shapes = ", ".join(shape_str(p.shape) for p in objs)
        raise ValueError(f"items: batch shapes {shapes} do not join along the first axis") from None


class Batched:
    """A batch of group elements held as one read-only NumPy array.

    Subclasses set ``_trail`` (the trailing shape of one element), ``_unit`` (the identity
    element) and ``_double_cover`` (whether ``q`` and ``-q`` are the same element).
    """

    __slots__ = ("_data",)
    #: NumPy defers binary operators to these classes, so ``array * pose`` is a TypeError.
    __array_ufunc__ = None
    _trail: ClassVar[tuple[int, ...]] = ()
    _unit: ClassVar[FloatArray]
    _double_cover: ClassVar[bool] = False
    _data: FloatArray

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        _CLASSES.append(cls)
        if _PYTREES["done"]:
            _register(_tree_util(), cls)
        elif "jax" in sys.modules:
            register_pytrees()

    @classmethod
    def _wrap(cls: type[_B], a: FloatArray) -> _B:
        """Take ownership of the new array ``a`` (no validation, no copy)."""
        obj = _new(cls)
        obj._hold(a)
        return obj

    def _hold(self, a: Any) -> None:
        """Hold the new array ``a`` as this object's data: read-only for NumPy; another
        library's array (no read-only flag) registers the pytrees on first sight."""
        if isinstance(a, np.ndarray):
            a.setflags(write=False)
        else:
            seen(a)
        self._data = a

    # -- the array and the batch ------------------------------------------------------

    @property
    def A(self) -> FloatArray:
        """The wrapped array (read-only), shape ``(*shape, *trailing)``."""
        return self._data

    @property
    def shape(self) -> tuple[int, ...]:
        """The batch shape: ``()`` for a single pose."""
        a = self._data
        return a.shape[: a.ndim - len(self._trail)]

    def __len__(self) -> int:
        a = self._data
        if a.ndim == len(self._trail):
            raise TypeError(f"len() of a single {type(self).__name__}: its batch shape is ()")
        return a.shape[0]

    def __bool__(self) -> bool:
        return True

    def __iter__(self: _B) -> Iterator[_B]:
        a = self._data
        if a.ndim == len(self._trail):
            raise TypeError(f"iteration over a single {type(self).__name__}: its batch shape is ()")
        wrap = type(self)._wrap
        if type(a) is not _ND:
            return (wrap(a[i, ...]) for i in range(a.shape[0]))
        return (wrap(x) for x in a)

    def __getitem__(self: _B, index: Any) -> _B:
        key = index if isinstance(index, tuple) else (index,)
        rest = (slice(None),) * len(self._trail)
        try:
            out = self._data[key + rest]
        except IndexError as exc:
            raise IndexError(
                f"index {index!r} does not apply to a {type(self).__name__} of batch shape "
                f"{shape_str(self.shape)}: {exc}"
            ) from None
        return type(self)._wrap(out)

    @classmethod
    def concatenate(cls: type[_B], items: Iterable[_B]) -> _B:
        """Join objects along the first batch axis; a single one counts as a batch of one.

        As ``scipy.spatial.transform.Rotation.concatenate``: shapes ``()`` and ``(3,)``
        give ``(4,)``; ``(2, 5)`` and ``(1, 5)`` give ``(3, 5)``.

        Parameters
        ----------
        items : iterable of objects of this class (or of a subclass: unit quaternions join
            a ``Quaternion.concatenate`` as plain quaternions)

        Returns
        -------
        object of this class, batch shape ``(N, ...)``

        Raises
        ------
        TypeError
            For an item of another class.
        ValueError
            For no items, or batch shapes that differ beyond their first axis.

        Examples
        --------
        >>> from posekit import SE3
        >>> SE3.concatenate([SE3.Tx(1.0), SE3.Ty([1.0, 2.0])]).shape
        (3,)
        """
        objs = list(items)
        if not objs:
            raise ValueError(f"items: expected at least one {cls.__name__}, got none")
        for k, p in enumerate(objs):
            if not isinstance(p, cls):
                raise TypeError(f"items[{k}]: expected {cls.__name__}, got {describe(p)}")
        parts = [p._data for p in objs]
        if (xp := eager_other(*parts)) is not None:
            return cls._wrap(_joined(xp, objs, len(cls._trail)))
        parts = [p._data if p.shape else p._data[None] for p in objs]
        try:
            out = np.concatenate(parts, axis=0)
        except ValueError:
            shapes = ", ".join(shape_str(p.shape) for p in objs)
            raise ValueError(
                f"items: batch shapes {shapes} do not join along the first axis"
            ) from None
        return cls._wrap(out)

    @classmethod
    def identity(cls: type[_B], shape: int | tuple[int, ...] = (), *, like: object = None) -> _B:
        """The identity element, repeated over the batch shape ``shape``.

        Parameters
        ----------
        shape : int or tuple of int
        like : array or pose object, optional
            Build the array in this array's library, dtype and device (a torch tensor, a
            JAX array, a NumPy float32 array, ...); NumPy float64 by default.

        Returns
        -------
        object of this class, batch shape ``shape``

        Examples
        --------
        >>> from posekit import SO3
        >>> SO3.identity(3).shape, SO3.identity() == SO3()
        ((3,), True)
        """
        unit = np.broadcast_to(cls._unit, (*batch_shape(shape), *cls._trail)).copy()
        return cls._wrap(made_like(unit, like))

    # -- comparison ---------------------------------------------------------------------

    def _pair(self, other: object, what: str) -> tuple[FloatArray, FloatArray]:
        if type(other) is not type(self):
            raise TypeError(f"other: expected {type(self).__name__}, got {describe(other)}")
        a, b = self._data, other._data
        k = len(self._trail)
        try:
            np.broadcast_shapes(a.shape[: a.ndim - k], b.shape[: b.ndim - k])
        except ValueError:
            raise ValueError(
                f"{what}: batch shapes {shape_str(self.shape)} and "
                f"{shape_str(other.shape)} do not broadcast"
            ) from None
        return a, b

    def _axes(self) -> tuple[int, ...]:
        return tuple(range(-len(self._trail), 0))

    def _foreign_eq(self, a: Any, b: Any) -> Any:
        xp = eager_foreign((a, b))
        axes = self._axes()
        eq = xp.all(a == b, axis=axes)
        if self._double_cover:
            eq = eq | xp.all(a == -b, axis=axes)
        return eq

    def _foreign_close(self, a: Any, b: Any, atol: float | None) -> Any:
        xp = eager_foreign((a, b))
        ref = np.empty(0, dtype=np.float32 if xp.finfo(a.dtype).bits == 32 else np.float64)
        tol = close_atol(ref, atol)
        axes = self._axes()
        err = xp.max(xp.abs(a - b), axis=axes)
        if self._double_cover:
            err = xp.minimum(err, xp.max(xp.abs(a + b), axis=axes))
        return err <= tol

    def __eq__(self, other: object) -> Any:
        """Exact equality per pose (``q`` and ``-q`` are equal unit quaternions).

        On NumPy a bool for one pose, else an array of bool; on other array libraries an
        array of bool of that library, shape ``(...)`` (0-d for one pose).
        """
        if type(other) is not type(self):
            return NotImplemented
        a, b = self._pair(other, "==")
        if type(a) is not _ND or type(b) is not _ND:
            return self._foreign_eq(a, b)
        eq = (a == b).all(axis=self._axes())
        if self._double_cover:
            eq |= (a == -b).all(axis=self._axes())
        return eq if eq.ndim else bool(eq)

    def __ne__(self, other: object) -> Any:
        eq = self.__eq__(other)
        if eq is NotImplemented:
            return eq
        return not eq if isinstance(eq, bool) else ~eq

    __hash__ = None  # type: ignore[assignment]

    def isclose(self, other: object, atol: float | None = None) -> Any:
        """Whether each pose equals ``other``'s to within ``atol``, elementwise.

        ``max |A - B| <= atol`` over the entries of each pose (for unit quaternions the
        smaller of ``max |q1 - q2|`` and ``max |q1 + q2|``: ``q`` and ``-q`` are one
        rotation). Batch shapes broadcast.

        Parameters
        ----------
        other : object of the same class
        atol : float, optional
            Default 1e-10 (float64) or 1e-5 (float32).

        Returns
        -------
        bool or ndarray of bool, shape (...)

        Examples
        --------
        >>> from posekit import SO3
        >>> SO3.Rx(0.3).isclose(SO3.Rx(0.3 + 1e-12)), SO3.Rx(0.3) == SO3.Rx(0.3 + 1e-12)
        (True, False)
        """
        a, b = self._pair(other, "isclose")
        if type(a) is not _ND or type(b) is not _ND:
            return self._foreign_close(a, b, atol)
        tol = close_atol(a, atol)
        err = np.abs(a - b).max(axis=self._axes())
        if self._double_cover:
            err = np.minimum(err, np.abs(a + b).max(axis=self._axes()))
        ok = err <= tol
        return ok if ok.ndim else bool(ok)

    # -- text, pickling, copying --------------------------------------------------------

    def __repr__(self) -> str:
        name = type(self).__name__
        a = self._data
        if type(a) is not _ND:
            return f"{name}({a!r}{self._repr_check()})"
        if a.size == 0:
            return f"{name}.identity({self.shape!r})"
        prefix = f"{name}(array("
        if a.size > int(np.get_printoptions()["threshold"]):
            body = np.array2string(a, separator=", ", prefix=prefix)  # summarised, like NumPy
        else:
            body = _nested(a.tolist(), len(prefix))
        dtype = "" if a.dtype == np.float64 else f", dtype={a.dtype}"
        return f"{prefix}{body}{dtype}){self._repr_check()})"

    def _repr_check(self) -> str:
        """``", check=False"`` when the constructor would refuse the data (built unchecked)."""
        try:
            type(self)(self._data)  # type: ignore[call-arg]
        except (ValueError, TypeError):
            return ", check=False"
        return ""

    def _str_single(self) -> str:
        return np.array2string(self._host() + 0.0, precision=4, suppress_small=True)

    def _host(self) -> FloatArray:
        """The wrapped values as a NumPy array (for text; see :func:`host`)."""
        h = host(self._data)
        if h is None:
            raise TypeError(f"str() of a traced {type(self).__name__}: its values are unknown")
        return h

    def _str_lines(self, flat: FloatArray) -> list[str]:
        """One line per element of ``flat`` (shape ``(n, *trailing)``): its entries."""
        return [", ".join(f"{v + 0.0:.4g}" for v in x.ravel().tolist()) for x in flat]

    def __str__(self) -> str:
        if type(self._data) is not _ND:
            if host(self._data) is None:
                return repr(self)
            return str(type(self)._wrap(np.array(self._host())))
        shape = self.shape
        if not shape:
            return self._str_single()
        n = int(np.prod(shape))
        if n == 0:
            return repr(self)
        opts = np.get_printoptions()
        edge = int(opts["edgeitems"])
        pick = np.arange(n)
        if n > int(opts["threshold"]) and n > 2 * edge:
            pick = np.concatenate((pick[:edge], pick[n - edge :]))
        flat = self._data.reshape(n, *self._trail)[pick]
        labels = np.stack(np.unravel_index(pick, shape), axis=-1).tolist()
        lines = [
            f"[{', '.join(map(str, i))}]: {s}"
            for i, s in zip(labels, self._str_lines(flat), strict=True)
        ]
        if len(pick) < n:
            lines.insert(edge, "...")
        return "\n".join(lines)

    def print(self, label: str | None = None, file: SupportsWrite | None = None) -> None:
        """Print ``str(self)``, after ``label =`` if given (as spatialmath-python's ``print``).

        Parameters
        ----------
        label : str, optional
            Written first, followed by `` =`` and a space (or, for a batch, a new line).
        file : file-like, optional
            Where to print (anything with ``write``); standard output by default.

        Examples
        --------
        >>> from posekit import SO3
        >>> SO3.Rz([0.0, 0.5]).print("R")
        R =
        [0]: rpy/xyz = (0, 0, 0) rad
        [1]: rpy/xyz = (0, 0, 0.5) rad
        """
        text = str(self)
        if label is not None:
            if not isinstance(label, str):
                raise TypeError(f"label: expected a string, got {label!r}")
            text = f"{label} =" + ("\n" if "\n" in text else " ") + text
        out = sys.stdout if file is None else file
        out.write(text + "\n")

    def _repr_html_(self) -> str:
        title = type(self).__name__
        if self.shape:
            title += f", batch shape {shape_str(self.shape)}"
        return f"<pre>{title}\n{str(self).translate(_HTML_ESCAPES)}</pre>"

    def __reduce__(self) -> tuple[Any, ...]:
        a = self._data
        return (_rebuild, (type(self), np.array(a) if type(a) is _ND else own(a)))

    def __copy__(self: _B) -> _B:
        return self

    def __deepcopy__(self: _B, memo: dict[int, Any]) -> _B:
        return self
