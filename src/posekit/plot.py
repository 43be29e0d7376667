"""Seeing poses: coordinate frames drawn in 3D axes, and animations between poses.

Glossary
--------
frame
    The three unit axes of a pose ``T = [[R, t], [0, 1]]`` drawn from its origin: axis i runs
    from ``t`` to the tip ``homtrans(T, length * e_i) = t + length * R e_i``, the i-th column
    of R scaled (the columns of ``ᴬRʙ`` are B's axes expressed in A). Tips are labelled
    ``X_A``, ``Y_A``, ``Z_A`` and the origin ``{A}``.
style
    ``"arrow"`` lines with arrow heads in one colour, ``"line"`` the same without heads,
    ``"rgb"`` arrow heads with the x, y and z axes in red, green and blue.
batch
    A stack of poses ``(..., 4, 4)`` is drawn in one call with one ``Line3DCollection`` per
    axis (and one per axis for the heads): the cost grows with the number of segments, not
    with Python calls. Frames are labelled when there are at most ``MAX_LABELLED`` of them
    or when they are given one name each.
animation
    :func:`tranimate` moves one frame along the path from ``start`` to ``T`` (or along a
    batch of poses), rotations by slerp and translations linearly (:func:`trinterp`).

matplotlib (the ``plot`` extra) is imported inside the functions: ``import posekit.plot``
works without it, and ``import posekit`` never imports it.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache
from typing import TYPE_CHECKING, Any

import numpy as np

from ._checks import FloatArray, as_real, choice
from .core.interp import trinterp
from .core.transforms import homtrans, r2t

if TYPE_CHECKING:
    from matplotlib.animation import FuncAnimation

__all__ = [
    "MAX_LABELLED",
    "MOVIE_SUFFIXES",
    "FrameArtists",
    "default_length",
    "tranimate",
    "trplot",
]

#: A batch of more frames than this is drawn without labels unless each frame has a name.
MAX_LABELLED = 10
#: The movie files :func:`tranimate` writes: ``.gif`` (pillow) and ``.mp4`` (ffmpeg).
MOVIE_SUFFIXES = (".gif", ".mp4")

_STYLES = ("arrow", "line", "rgb")
_RGB = ("red", "green", "blue")
_HEAD_LENGTH, _HEAD_WIDTH = 0.15, 0.05  # fractions of the axis length
_LABEL_AT, _ORIGIN_AT = 1.12, -0.08  # label positions, fractions of the axis length
_MARGIN = 0.06  # of the largest extent, added to each side of the limits
_TICKS = 4  # tick intervals on the longest side of the box; fewer on shorter sides
_PLAIN_NAME = re.compile(r"[A-Za-z0-9]+")
_NEEDS_MPL = "posekit.plot needs matplotlib: pip install 'posekit[plot]'"


@dataclass(frozen=True)
class FrameArtists:
    """The artists :func:`trplot` drew, for restyling or checking.

    Attributes
    ----------
    ax : mpl_toolkits.mplot3d.Axes3D
        The axes drawn into.
    axes : tuple of three Line3DCollection
        The x, y and z axes; segment k of ``axes[i]`` runs from the origin of frame k to the
        tip of its axis i.
    heads : tuple of Line3DCollection
        Arrow heads of the x, y and z axes, four segments per frame from the tip back
        (``()`` for style ``"line"``).
    axis_labels : tuple of Text3D
        ``X``, ``Y``, ``Z`` labels of each labelled frame, in that order (``()`` when not
        labelled or with ``axislabels=False``).
    frame_labels : tuple of Text3D
        The origin label ``{name}`` of each named frame.
    """

    ax: Any
    axes: tuple[Any, ...]
    heads: tuple[Any, ...]
    axis_labels: tuple[Any, ...]
    frame_labels: tuple[Any, ...]


# -- geometry (pure NumPy) ------------------------------------------------------------


def _poses(T: object, name: str = "T") -> FloatArray:
    """Poses from an array or an object with an ``.A`` array, as ``(N, 4, 4)``."""
    a = as_real(T if isinstance(T, np.ndarray) else getattr(T, "A", T), name, convert_foreign=True)
    if a.ndim >= 2 and a.shape[-2:] == (3, 3):
        a = r2t(a)
    elif a.ndim < 2 or a.shape[-2:] != (4, 4):
        raise ValueError(
            f"{name}: expected shape (..., 4, 4) or (..., 3, 3) (or an object with such an "
            f"array as .A), got shape {a.shape}"
        )
    flat = a.reshape(-1, 4, 4)
    if flat.shape[0] == 0:
        raise ValueError(f"{name}: expected at least one pose, got shape {a.shape}")
    return flat


def _local_points(length: float) -> FloatArray:
    """Points in frame coordinates, ``(20, 3)``: origin, 3 tips, 12 head ends, 4 labels."""
    eye = np.eye(3)
    h, w = length * (1.0 - _HEAD_LENGTH), length * _HEAD_WIDTH
    heads = [
        h * eye[i] + sign * w * eye[j]
        for i in range(3)
        for j in (k for k in range(3) if k != i)
        for sign in (1.0, -1.0)
    ]
    origin_label = np.full((1, 3), _ORIGIN_AT * length)
    return np.vstack(
        (np.zeros((1, 3)), length * eye, heads, _LABEL_AT * length * eye, origin_label)
    )


@dataclass(frozen=True)
class _Geometry:
    """World coordinates of everything drawn for N frames."""

    points: FloatArray  # (N, 20, 3) in the order of _local_points

    def shafts(self, i: int) -> FloatArray:
        """Segments ``(N, 2, 3)`` from each origin to the tip of axis i."""
        p = self.points
        return np.stack((p[:, 0], p[:, 1 + i]), axis=1)

    def heads(self, i: int) -> FloatArray:
        """Segments ``(4 N, 2, 3)`` from the tip of axis i back to its four head ends."""
        p = self.points
        ends = p[:, 4 + 4 * i : 8 + 4 * i]
        tips = np.broadcast_to(p[:, 1 + i, None], ends.shape)
        return np.stack((tips, ends), axis=2).reshape(-1, 2, 3)

    def label_at(self, k: int, i: int) -> FloatArray:
        """Where the label of axis i (0-2) or of the origin (3) of frame k goes."""
        return self.points[k, 16 + i]

    def bounds(self) -> tuple[FloatArray, FloatArray]:
        flat = self.points.reshape(-1, 3)
        return flat.min(axis=0), flat.max(axis=0)


def _geometry(P: FloatArray, length: float) -> _Geometry:
    return _Geometry(homtrans(P[:, None], _local_points(length)))


def _scene_length(P: FloatArray) -> float:
    """A fifth of the largest side of the box around the origins of P, at least 1."""
    t = P[:, :3, 3]
    return max(1.0, float((t.max(axis=0) - t.min(axis=0)).max()) / 5.0)


def _length(length: object, P: FloatArray) -> float:
    return _scene_length(P) if length is None else _positive(length, "length")


def _positive(x: object, name: str) -> float:
    v = float(x)  # type: ignore[arg-type]
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{name}: expected a finite positive number, got {x!r}")
    return v


# -- matplotlib ------------------------------------------------------------------------


def _mpl() -> Any:
    try:
        import matplotlib
    except ImportError:
        raise ImportError(_NEEDS_MPL) from None
    return matplotlib


def _new_axes() -> Any:
    _mpl()
    import matplotlib.pyplot as plt

    ax = plt.figure().add_subplot(projection="3d")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    return ax


def _close(fig: Any) -> None:
    import matplotlib.pyplot as plt

    plt.close(fig)


def _colours(style: str, color: object) -> tuple[Any, Any, Any]:
    """One colour per axis from ``color``: a single colour or a sequence of three."""
    from matplotlib.colors import is_color_like

    if style == "rgb":
        if color is not None:
            raise ValueError(f"color: style 'rgb' colours the axes red, green, blue; got {color!r}")
        return _RGB
    if color is None:
        return ("C0", "C0", "C0")
    if is_color_like(color):
        return (color, color, color)
    if (
        isinstance(color, Sequence)
        and not isinstance(color, str)
        and len(color) == 3
        and all(is_color_like(c) for c in color)
    ):
        return (color[0], color[1], color[2])
    raise ValueError(
        f"color: expected a matplotlib colour or a sequence of three (x, y, z), got {color!r}"
    )


def _names(frame: object, n: int) -> tuple[list[str | None], bool]:
    """The name of each frame and whether the frames are labelled at all."""
    if frame is None:
        return [None] * n, n <= MAX_LABELLED
    if isinstance(frame, str):
        if n == 1:
            return [frame], True
        return [f"{frame}{k}" for k in range(n)], n <= MAX_LABELLED
    if isinstance(frame, Sequence) and len(frame) == n and all(isinstance(f, str) for f in frame):
        return list(frame), True
    raise ValueError(
        f"frame: expected a name or a sequence of {n} names (one per frame), got {frame!r}"
    )


def _label(ax: Any, at: FloatArray, axis: str, name: str | None, colour: Any) -> Any:
    """A tip label ``X_A`` (``axis="X"``) or an origin label ``{A}`` (``axis=""``)."""
    if name is None:
        text, math_ok = axis, True
    elif _PLAIN_NAME.fullmatch(name):
        text = f"${axis}_{{{name}}}$" if axis else f"$\\{{{name}\\}}$"
        math_ok = True
    else:
        text, math_ok = (f"{axis}_{name}" if axis else f"{{{name}}}"), False
    return ax.text(*at, text, color=colour, ha="center", va="center", parse_math=math_ok)


def _draw(
    ax: Any, g: _Geometry, style: str, colours: tuple[Any, Any, Any], width: float
) -> tuple[tuple[Any, ...], tuple[Any, ...]]:
    """Add the axis and head collections for the frames of ``g``."""
    from mpl_toolkits.mplot3d.art3d import Line3DCollection  # type: ignore[import-untyped]

    axes, heads = [], []
    for i in range(3):
        c = Line3DCollection(g.shafts(i), colors=[colours[i]], linewidths=width)
        ax.add_collection3d(c)
        axes.append(c)
        if style != "line":
            h = Line3DCollection(g.heads(i), colors=[colours[i]], linewidths=width)
            ax.add_collection3d(h)
            heads.append(h)
    return tuple(axes), tuple(heads)


def _labels(
    ax: Any,
    g: _Geometry,
    names: list[str | None],
    colours: tuple[Any, Any, Any],
    axislabels: bool,
) -> tuple[tuple[Any, ...], tuple[Any, ...]]:
    origin_colour = "black" if colours == _RGB else colours[0]
    tips: list[Any] = []
    origins: list[Any] = []
    for k, name in enumerate(names):
        if axislabels:
            tips += [_label(ax, g.label_at(k, i), "XYZ"[i], name, colours[i]) for i in range(3)]
        if name is not None:
            origins.append(_label(ax, g.label_at(k, 3), "", name, origin_colour))
    return tuple(tips), tuple(origins)


def _ticks(ax: Any, spans: FloatArray) -> None:
    """Tick intervals in proportion to each side of the box, so that labels do not crowd."""
    from matplotlib.ticker import MaxNLocator

    longest = max(float(spans.max()), 1e-300)
    for axis, span in zip((ax.xaxis, ax.yaxis, ax.zaxis), spans, strict=True):
        bins = max(2, round(_TICKS * float(span) / longest))
        axis.set_major_locator(MaxNLocator(nbins=bins, steps=[1, 2, 2.5, 5, 10]))


def _fit(ax: Any, lo: FloatArray, hi: FloatArray, had_data: bool) -> None:
    """Limits that cover ``[lo, hi]`` (and earlier data) with a margin, with equal aspect."""
    ax.auto_scale_xyz(*np.stack((lo, hi), axis=1), had_data=had_data)
    lo = np.array([ax.xy_dataLim.x0, ax.xy_dataLim.y0, ax.zz_dataLim.x0])
    hi = np.array([ax.xy_dataLim.x1, ax.xy_dataLim.y1, ax.zz_dataLim.x1])
    span = hi - lo
    pad = _MARGIN * max(float(span.max()), 1e-9)
    lo, hi = lo - pad, hi + pad
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple(hi - lo))
    _ticks(ax, hi - lo)


def _title(ax: Any, title: object) -> None:
    if title is None:
        return
    if not isinstance(title, str):
        raise TypeError(f"title: expected a str, got {title!r}")
    ax.set_title(title)


# -- public ------------------------------------------------------------------------------


def trplot(
    T: object,
    frame: str | Sequence[str] | None = None,
    color: object = None,
    length: float | None = None,
    style: str = "arrow",
    ax: Any = None,
    axislabels: bool = True,
    width: float = 1.5,
    title: str | None = None,
) -> FrameArtists:
    """Draw the coordinate frame of each pose in a 3D axes.

    Axis i of a pose ``T = [[R, t], [0, 1]]`` is drawn from ``t`` to
    ``homtrans(T, length * e_i) = t + length R e_i``. The axes get limits that cover every
    origin, tip and label (and what they held before) with a margin, equal aspect, and tick
    intervals in proportion to the sides of the box so that tick labels do not crowd.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4) or (..., 3, 3), or an object with such an ``.A``
        One pose or a batch; a batch is drawn in one call.
    frame : str or sequence of str, optional
        Name of the frame: tips labelled ``X_A``, ``Y_A``, ``Z_A`` and the origin ``{A}``.
        A batch takes one name per frame, or one name ``A`` that labels them ``A0``,
        ``A1``, ... With no name the tips read ``X``, ``Y``, ``Z``. A batch of more than
        ``MAX_LABELLED`` frames is labelled only when given one name per frame.
    color : matplotlib colour or sequence of three, optional
        Colour of all axes, or of the x, y and z axes; default ``"C0"``.
    length : float, optional
        Length of the drawn axes; default :func:`default_length` of ``T``, which grows with
        the extent of the scene (1 for frames within 5 units of each other).
    style : {"arrow", "line", "rgb"}
        Arrow heads, plain lines, or arrow heads with red, green, blue axes.
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        Axes to draw into; default a new figure with 3D axes (shown inline in a notebook).
    axislabels : bool
        Label the axis tips.
    width : float
        Line width.
    title : str, optional
        Title of the axes.

    Returns
    -------
    FrameArtists
        The axes and the collections and labels drawn.

    Examples
    --------
    >>> import posekit as pk
    >>> from posekit.plot import trplot
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot(projection="3d")
    >>> drawn = trplot(pk.transl(1, 2, 3) @ pk.trotz(0.3), frame="A", ax=ax)
    >>> [t.get_text() for t in drawn.axis_labels + drawn.frame_labels]
    ['$X_{A}$', '$Y_{A}$', '$Z_{A}$', '$\\\\{A\\\\}$']
    """
    _mpl()
    style = choice(style, "style", _STYLES)
    P = _poses(T)
    g = _geometry(P, _length(length, P))
    names, labelled = _names(frame, len(P))
    colours = _colours(style, color)
    lw = _positive(width, "width")
    if ax is None:
        ax = _new_axes()
    had_data = ax.has_data()
    axes, heads = _draw(ax, g, style, colours, lw)
    tips, origins = _labels(ax, g, names, colours, axislabels) if labelled else ((), ())
    _fit(ax, *g.bounds(), had_data)
    _title(ax, title)
    return FrameArtists(ax, axes, heads, tips, origins)


def default_length(T: object) -> float:
    """The axis length :func:`~posekit.plot.trplot` and ``tranimate`` draw when given none.

    A fifth of the largest side of the box around the origins of the poses, and at least 1:
    unit axes for frames within 5 units of each other, longer ones in a larger scene.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4) or (..., 3, 3), or an object with such an ``.A``

    Returns
    -------
    float

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> from posekit.plot import default_length
    >>> T = pk.transl(100, 0, 0)
    >>> default_length(T), default_length(np.stack([np.eye(4), T]))
    (1.0, 20.0)
    """
    return _scene_length(_poses(T))


def _path(T: object, start: object, nframes: int | None) -> FloatArray:
    """The poses of the animation frames, ``(F, 4, 4)``."""
    P = _poses(T)
    if start is not None:
        S = _poses(start, "start")
        if len(S) != 1:
            raise ValueError(f"start: expected one pose, got {len(S)}")
        P = np.concatenate((S, P))
    elif len(P) == 1:
        P = np.concatenate((np.eye(4)[None], P))
    if nframes is None:
        return P
    u = np.linspace(0.0, len(P) - 1.0, _count(nframes, "nframes", 2))
    k = np.minimum(np.floor(u).astype(int), len(P) - 2)
    return trinterp(P[k], P[k + 1], u - k)


def _count(n: object, name: str, least: int) -> int:
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < least:
        raise ValueError(f"{name}: expected an integer >= {least}, got {n!r}")
    return int(n)


def _updater(g: _Geometry, drawn: FrameArtists) -> Callable[[int], list[Any]]:
    """The function that moves the artists of one frame to pose k of ``g``."""

    def update(k: int) -> list[Any]:
        now = _Geometry(g.points[k : k + 1])
        for i in range(3):
            drawn.axes[i].set_segments(now.shafts(i))
            if drawn.heads:
                drawn.heads[i].set_segments(now.heads(i))
        for i, text in enumerate(drawn.axis_labels):
            text.set_position_3d(now.label_at(0, i))
        for text in drawn.frame_labels:
            text.set_position_3d(now.label_at(0, 3))
        return [*drawn.axes, *drawn.heads, *drawn.axis_labels, *drawn.frame_labels]

    return update


@cache
def _animation_class() -> type[FuncAnimation]:
    from matplotlib.animation import FuncAnimation

    class PoseAnimation(FuncAnimation):
        """A FuncAnimation that shows inline in a notebook whatever ``animation.html`` says."""

        def _repr_html_(self) -> str:
            html = super()._repr_html_()
            return html if html is not None else self.to_jshtml()

    return PoseAnimation


def _writer(movie: object, fps: int) -> Any:
    """The movie writer for a ``.gif`` (pillow) or ``.mp4`` (ffmpeg) file name."""
    from matplotlib import animation

    if not isinstance(movie, str | os.PathLike):
        raise TypeError(f"movie: expected a file name, got {movie!r}")
    suffix = os.path.splitext(os.fsdecode(movie))[1].lower()
    writer: animation.AbstractMovieWriter
    if suffix == ".gif":
        writer = animation.PillowWriter(fps=fps)
    elif suffix == ".mp4":
        if not animation.writers.is_available("ffmpeg"):
            raise RuntimeError(
                f"movie: writing {os.fsdecode(movie)!r} needs ffmpeg, which was not found; "
                "install ffmpeg or write a .gif"
            )
        writer = animation.FFMpegWriter(fps=fps)
    else:
        raise ValueError(f"movie: expected a file name ending in .gif or .mp4, got {movie!r}")
    return writer


def tranimate(
    T: object,
    start: object = None,
    nframes: int | None = 50,
    fps: int = 25,
    movie: str | os.PathLike[str] | None = None,
    *,
    ax: Any = None,
    frame: str | None = None,
    color: object = None,
    length: float | None = None,
    style: str = "arrow",
    axislabels: bool = True,
    width: float = 1.5,
    dpi: float | None = None,
    title: str | None = None,
) -> FuncAnimation:
    """Animate a frame moving from ``start`` to ``T``, or along a batch of poses.

    The path is ``trinterp(P_k, P_k+1, s)`` between consecutive poses ``P`` (``start``, or
    the identity, then ``T``): rotations by slerp, translations linearly, sampled at
    ``nframes`` evenly spaced points from the first pose to the last.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4) or (..., 3, 3), or an object with such an ``.A``
        The final pose, or a batch of poses to pass through.
    start : array_like, shape (4, 4) or (3, 3), optional
        The first pose; default the identity for a single ``T``, the first pose of a batch.
    nframes : int or None
        Number of animation frames; None plays the poses as given, one frame each.
    fps : int
        Frames per second.
    movie : str or path, optional
        Also write the animation to this ``.gif`` (pillow) or ``.mp4`` (ffmpeg) file.
    ax, frame, color, length, style, axislabels, width, title
        As for :func:`trplot` (one frame name; the default length is that of the path).
    dpi : float, optional
        Resolution of the movie; default the figure's.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        Keep a reference until shown (``plt.show()``); in a notebook it displays inline.

    Raises
    ------
    RuntimeError
        For an ``.mp4`` movie when ffmpeg is not available.

    Examples
    --------
    >>> import posekit as pk
    >>> from posekit.plot import tranimate
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot(projection="3d")
    >>> anim = tranimate(pk.transl(1, 0, 0) @ pk.trotz(1.0), nframes=3, ax=ax)
    >>> anim.to_jshtml().startswith("\\n<link")
    True
    """
    _mpl()
    style = choice(style, "style", _STYLES)
    P = _path(T, start, nframes)
    g = _geometry(P, _length(length, P))
    fps = _count(fps, "fps", 1)
    if frame is not None and not isinstance(frame, str):
        raise ValueError(f"frame: expected one name, got {frame!r}")
    colours = _colours(style, color)
    lw = _positive(width, "width")
    writer = None if movie is None else _writer(movie, fps)
    own_figure = ax is None
    if ax is None:
        ax = _new_axes()
    had_data = ax.has_data()
    first = _Geometry(g.points[:1])
    axes, heads = _draw(ax, first, style, colours, lw)
    tips, origins = _labels(ax, first, [frame], colours, axislabels)
    _fit(ax, *g.bounds(), had_data)
    _title(ax, title)

    update = _updater(g, FrameArtists(ax, axes, heads, tips, origins))
    anim = _animation_class()(ax.figure, update, frames=len(P), interval=1000.0 / fps)
    if writer is not None:
        anim.save(os.fsdecode(movie), writer=writer, dpi=dpi)  # type: ignore[arg-type]
    if own_figure and "inline" in _mpl().get_backend():
        _close(ax.figure)  # a notebook shows the animation, not also a still of its figure
    return anim
