"""The ``posekit`` command: paste a pose, see it in every representation.

A pose is written as a chain of terms composed left to right, ``T = T1 T2 ...``; each term
is a word followed by a fixed number of numbers::

    posekit show transl 1 2 3 rpy 10 20 30 --deg
    posekit show eul 0.1 0.2 0.3 --json
    posekit show matrix - < pose.txt

The output gives the matrix, the translation, ZYZ Euler angles (both solutions), RPY in both
orders, angle and axis, the rotation vector and the unit quaternion in both layouts, with a
note where the pose is at or near a singularity of a representation.

A ``matrix`` takes 9 (R), 12 ([R t] row by row, KITTI's 3x4) or 16 numbers (T) and must be
a rotation within ``--atol`` (default :data:`ATOL`); ``--fix`` takes the nearest rotation of
one within :data:`FIX_LIMIT` of SO(3) and says how far it moved. The matrix is printed to
nine significant digits, so the printout read back by ``matrix -`` is the same pose.
``matrix -`` reads standard input in chunks and stops after 17 numbers, in bounded memory.
``--plot FILE`` and ``--animate FILE`` write exactly ``FILE``, in the format of its suffix,
and say so in one line on standard error (``posekit: wrote FILE (picture)``).

Exit status: 0 on success, 2 for bad input (with a one-line message on standard error that
names the problem and the term's usage), 1 when a file cannot be written or a plotting
requirement (matplotlib, ffmpeg) is missing. Nothing read is evaluated as code: numbers are
read with ``float`` and must be finite.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, NoReturn

import numpy as np

from ._checks import FloatArray
from ._checks.poses import rotation_error
from ._cli_report import ATOL, NEAR, as_json, num, report, text
from .core.angvec import angvec2tr
from .core.euler import eul2tr
from .core.quaternions import q2tr, qnorm
from .core.rotations import isrot, trnorm
from .core.rpy import rpy2tr
from .core.transforms import transl, trotx, troty, trotz
from .core.twovec import oa2tr
from .plot import MOVIE_SUFFIXES, default_length, tranimate, trplot

__all__ = ["ATOL", "FIX_LIMIT", "NEAR", "main"]

#: ``--fix`` takes the nearest rotation only of a matrix within this of SO(3) (max |RᵀR - I|).
FIX_LIMIT = 0.1

_SEPARATORS = re.compile(r"[\[\](),;]")
_EXACT = 1e-12  # a matrix this close to a rotation is one to rounding: --fix leaves it
_CHUNK = 4096  # characters of standard input read at a time
_LONGEST = 100  # characters in the longest word of standard input that can be a number
_EXAMPLE = "posekit show rotx 30 --deg"


class CliError(Exception):
    """Bad input: reported as ``posekit: error: <message>`` with exit status 2."""


class _EnvironmentProblem(Exception):
    """A file that cannot be written or a missing plotting requirement: exit status 1."""


@dataclass(frozen=True)
class _Options:
    deg: bool
    order: str
    fix: bool
    atol: float = ATOL

    @property
    def unit(self) -> str:
        return "deg" if self.deg else "rad"


@dataclass(frozen=True)
class _Term:
    """A word of the pose chain, the numbers it takes and how it makes a transform."""

    usage: str
    help: str
    build: Callable[[list[float], _Options, list[str]], FloatArray]
    counts: tuple[int, ...] = ()  # a run of numbers of one of these lengths (matrix)

    @property
    def name(self) -> str:
        return self.usage.split()[0]

    @property
    def count(self) -> int:
        return len(self.usage.split()) - 1


def _quat(v: list[float], o: _Options, notes: list[str]) -> FloatArray:
    n = float(qnorm(v))
    if n != 0.0 and abs(n - 1.0) > 1e-10:
        notes.append(f"quat: normalised (its norm was {num(n) if n < math.inf else '> 1e308'})")
    return q2tr(v)


def _layout(values: list[float]) -> FloatArray:
    """The 4x4 transform of 9 (R), 12 ([R t], 3x4) or 16 (T) numbers read row by row."""
    rows = len(values) // 4 if len(values) > 9 else 3
    T = np.eye(4)
    T[:rows, : len(values) // rows] = np.array(values).reshape(rows, -1)
    return T


def _problems(T: FloatArray, o: _Options) -> tuple[list[str], bool]:
    """What keeps T from being a pose within ``o.atol``, and whether --fix may repair it."""
    err, det = (float(x) for x in rotation_error(T[:3, :3]))
    bottom = float(np.abs(T[3] - (0.0, 0.0, 0.0, 1.0)).max())
    problems = []
    if not (err <= o.atol and det > 0.0):
        problems.append(f"not a rotation: max |R^T R - I| = {err:.3g}, det = {det:.6g}")
    if bottom > o.atol:
        problems.append(f"bottom row is ({', '.join(num(x) for x in T[3])}), not (0, 0, 0, 1)")
    return problems, err <= FIX_LIMIT and det > 0.0 and bottom <= FIX_LIMIT


def _kitti_hint(values: list[float], o: _Options) -> str:
    """A hint when 12 numbers look like R (row by row) followed by t."""
    if len(values) == 12 and isrot(np.array(values[:9]).reshape(3, 3), o.atol):
        return (
            "; the first 9 numbers form a rotation, but 12 numbers are read as [R t] row by "
            "row (r11 r12 r13 t1 r21 ... t3, KITTI's 3x4), not as R then t"
        )
    return ""


def _matrix(values: list[float], o: _Options, notes: list[str]) -> FloatArray:
    T = _layout(values)
    problems, fixable = _problems(T, o)
    if not problems and not (o.fix and float(rotation_error(T[:3, :3])[0]) > _EXACT):
        T[3] = (0.0, 0.0, 0.0, 1.0)  # within atol of it
        return T
    what = "; ".join(problems)
    if not o.fix:
        hint = _kitti_hint(values, o)
        raise CliError(f"matrix: {what} (use --fix for the nearest rotation, or --atol){hint}")
    if not fixable:
        raise CliError(
            f"matrix: {what}; --fix takes the nearest rotation only of a matrix within "
            f"{FIX_LIMIT:g} of one (max |R^T R - I|, and the bottom row) with det > 0: "
            "a reflection or a matrix this far off is not a rotation with errors"
            + _kitti_hint(values, o)
        )
    fixed = trnorm(T)
    moved = float(np.abs(fixed - T).max())
    notes.append(f"matrix: fixed: moved by {moved:.2g} to the nearest rotation (--fix)")
    return fixed


_TERMS = {
    t.name: t
    for t in (
        _Term("transl x y z", "translation", lambda v, o, n: transl(*v)),
        _Term("rotx a", "rotation about x", lambda v, o, n: trotx(v[0], o.unit)),
        _Term("roty a", "rotation about y", lambda v, o, n: troty(v[0], o.unit)),
        _Term("rotz a", "rotation about z", lambda v, o, n: trotz(v[0], o.unit)),
        _Term("eul phi theta psi", "ZYZ Euler angles", lambda v, o, n: eul2tr(v, unit=o.unit)),
        _Term(
            "rpy roll pitch yaw",
            "roll, pitch, yaw in the axis order of --order",
            lambda v, o, n: rpy2tr(v, order=o.order, unit=o.unit),
        ),
        _Term(
            "angvec theta x y z",
            "rotation by theta about the axis (x, y, z)",
            lambda v, o, n: angvec2tr(v[0], v[1:], o.unit),
        ),
        _Term("quat s x y z", "unit quaternion, scalar first", _quat),
        _Term(
            "oa ox oy oz ax ay az",
            "orientation and approach vectors",
            lambda v, o, n: oa2tr(v[:3], v[3:]),
        ),
        _Term(
            "matrix m11 m12 ... row by row (12 numbers: [R t], KITTI's 3x4), or matrix -",
            "9, 12 or 16 numbers row by row: R, [R t] (3x4, r11 r12 r13 t1 r21 ... t3, "
            "as KITTI) or T; - reads them from standard input",
            _matrix,
            (9, 12, 16),
        ),
    )
}
_TERM_NAMES = ", ".join(_TERMS)
_Chain = list[tuple[_Term, list[float]]]


# -- reading the chain -------------------------------------------------------------------


def _shown(token: str) -> str:
    return repr(token if len(token) <= 40 else token[:37] + "...")


def _number(token: str) -> float | None:
    try:
        return float(token.replace("\u2212", "-"))
    except ValueError:
        return None


def _needs(term: _Term, got: int | str) -> NoReturn:
    counts = term.counts or (term.count,)
    n = ", ".join(map(str, counts[:-1])) + " or " if len(counts) > 1 else ""
    what = "number" if counts == (1,) else "numbers"
    raise CliError(f"{term.name} needs {n}{counts[-1]} {what} ({term.usage}), got {got}")


def _numbers(term: _Term, tokens: list[str], where: str) -> list[float]:
    """The numbers of ``tokens``, all finite."""
    values = []
    for token in tokens:
        v = _number(token)
        if v is None or not math.isfinite(v):
            what = "a number" if v is None else "a finite number"
            raise CliError(f"{where}: expected {what}, got {_shown(token)} ({term.usage})")
        values.append(v)
    return values


def _run(tokens: list[str], i: int) -> list[str]:
    """The run of numbers starting at ``tokens[i]``."""
    j = i
    while j < len(tokens) and _number(tokens[j]) is not None:
        j += 1
    return tokens[i:j]


def _stdin_words(limit: int) -> list[str]:
    """The first ``limit`` words of standard input (fewer if it has fewer), read in chunks.

    Reading stops once it has ``limit`` words, so memory stays bounded whatever the size of
    the input; a word longer than any number is refused.
    """
    if sys.stdin is None:
        raise CliError("matrix -: there is no standard input to read")
    words: list[str] = []
    rest = ""
    try:
        while len(words) < limit:
            chunk = sys.stdin.read(_CHUNK)
            text = _SEPARATORS.sub(" ", rest + chunk)
            parts = text.split()
            rest = parts.pop() if chunk and parts and not text[-1].isspace() else ""
            if len(rest) > _LONGEST:
                raise CliError(f"matrix -: expected a number, got {_shown(rest)}")
            words += parts[: limit - len(words)]
            if not chunk:
                break
    except (OSError, ValueError) as exc:
        raise CliError(f"matrix -: cannot read standard input ({exc})") from None
    return words


def _stdin_tokens(term: _Term) -> list[str]:
    """The words of ``matrix -``, at most one more than the most numbers a matrix has.

    A leading ``matrix``, as in the command's own output, is skipped.
    """
    most = max(term.counts)
    words = _stdin_words(most + 2)
    if words and words[0].lower() == "matrix":
        words = words[1:]
    if not words:
        raise CliError(f"matrix -: standard input is empty ({term.usage})")
    return words[: most + 1]


def _take(term: _Term, tokens: list[str], i: int) -> tuple[list[float], int]:
    """The numbers of the term at ``tokens[i - 1]``, and the index after them."""
    if term.counts:
        stdin = i < len(tokens) and tokens[i] == "-"
        words = _stdin_tokens(term) if stdin else _run(tokens, i)
        values = _numbers(term, words, "matrix -" if stdin else "matrix")
        if len(values) > max(term.counts):
            _needs(term, f"more than {max(term.counts)}")
        if len(values) not in term.counts:
            _needs(term, len(values))
        return values, i + (1 if stdin else len(words))
    words = tokens[i : i + term.count]
    for k, word in enumerate(words):
        if word.lower() in _TERMS:
            words = words[:k]
            break
    if len(words) < term.count:
        _needs(term, len(words))
    return _numbers(term, words, term.name), i + term.count


def _parse(tokens: list[str]) -> _Chain:
    """The chain as ``(term, numbers)`` pairs; ``matrix -`` reads standard input."""
    if not tokens:
        raise CliError(f"no term given (posekit show TERM..., e.g. {_EXAMPLE})")
    chain: _Chain = []
    i = 0
    while i < len(tokens):
        term = _TERMS.get(tokens[i].lower())
        if term is None:
            if _number(tokens[i]) is None:
                raise CliError(f"unknown term {_shown(tokens[i])}; terms: {_TERM_NAMES}")
            if not chain:
                raise CliError(f"expected a term before {_shown(tokens[i])}; terms: {_TERM_NAMES}")
            previous, values = chain[-1]
            _needs(previous, len(values) + len(_run(tokens, i)))
        values, i = _take(term, tokens, i + 1)
        chain.append((term, values))
    return chain


# -- evaluating the chain ------------------------------------------------------------------


def _evaluate(chain: _Chain, o: _Options, notes: list[str]) -> FloatArray:
    """The product of the chain's transforms, left to right."""
    T = np.eye(4)
    for term, values in chain:
        try:
            with np.errstate(all="ignore"):
                T = T @ term.build(values, o, notes)
        except (ValueError, TypeError) as exc:
            raise CliError(f"{term.name}: {exc} ({term.usage})") from None
        if not np.isfinite(T).all():
            raise CliError(f"{term.name}: the numbers are too large, the pose overflows")
    return T


def _echo(chain: _Chain, o: _Options) -> str:
    parts = []
    for term, values in chain:
        if term.counts:
            parts.append(f"matrix({len(values)} numbers)")
        else:
            extra = f"; {o.order}" if term.name == "rpy" else ""
            parts.append(f"{term.name}({', '.join(num(v, 12, noise=0.0) for v in values)}{extra})")
    return " * ".join(parts)


# -- pictures --------------------------------------------------------------------------------


def _figure_suffixes() -> tuple[str, ...]:
    """The file suffixes matplotlib writes (``.png``, ``.pdf``, ``.svg``, ...)."""
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise _EnvironmentProblem(
            "--plot and --animate need matplotlib: pip install 'posekit[plot]'"
        ) from None
    return tuple(f".{s}" for s in Figure().canvas.get_supported_filetypes())


def _picture_path(option: str, path: str | None) -> str | None:
    """``path`` when it names a file whose suffix says a format ``option`` writes."""
    if path is None:
        return None
    example = "pose.png" if option == "--plot" else "pose.gif"
    if not path.strip():
        raise CliError(f"{option}: expected a file name such as {example}, got {path!r}")
    if os.path.isdir(path):
        raise CliError(
            f"{option}: {path!r} is a directory; expected a file name such as "
            f"{os.path.join(path, example)!r}"
        )
    suffixes = _figure_suffixes() if option == "--plot" else MOVIE_SUFFIXES
    suffix = os.path.splitext(path)[1]
    if suffix.lower() not in suffixes:
        got = f"suffix {suffix!r}" if suffix else "no suffix"
        raise CliError(
            f"{option}: expected a file name ending in one of {' '.join(suffixes)}, "
            f"got {path!r} ({got})"
        )
    return path


def _axes(T: FloatArray, title: str) -> tuple[Any, float]:
    """3D axes with the world frame drawn, and the axis length for the scene {0} and T."""
    from matplotlib.figure import Figure

    ax = Figure(figsize=(5, 5)).add_subplot(projection="3d")
    for axis in "xyz":
        getattr(ax, f"set_{axis}label")(axis)
    length = default_length(np.stack((np.eye(4), T)))
    trplot(np.eye(4), style="line", color="0.6", ax=ax, length=length)
    ax.set_title(title if len(title) <= 60 else title[:57] + "...", fontsize=10)
    return ax, length


def _pictures(T: FloatArray, plot: str | None, animate: str | None, title: str) -> None:
    """Draw T to ``plot`` and animate it to ``animate``, saying what was written."""
    for option, path in (("--plot", plot), ("--animate", animate)):
        if path is None:
            continue
        try:
            ax, length = _axes(T, title)
            if option == "--plot":
                trplot(T, frame="T", style="rgb", ax=ax, length=length)
                suffix = os.path.splitext(path)[1][1:].lower()
                ax.figure.savefig(path, format=suffix)
            else:
                tranimate(
                    T,
                    nframes=30,
                    fps=15,
                    movie=path,
                    ax=ax,
                    frame="T",
                    style="rgb",
                    dpi=80,
                    length=length,
                )
        except OSError as exc:
            raise _EnvironmentProblem(f"{option}: cannot write {path!r} ({exc})") from None
        except RuntimeError as exc:
            raise _EnvironmentProblem(f"{option}: {exc}") from None
        what = "picture" if option == "--plot" else "animation"
        print(f"posekit: wrote {path} ({what})", file=sys.stderr)


# -- the command -----------------------------------------------------------------------------


_TOP_HELP = f"""usage: posekit [-h] [--version] show [options] TERM [TERM ...]

See a pose in every representation.

commands:
  show        print a pose given as a chain of terms (posekit show --help)

options:
  -h, --help  show this help message and exit
  --version   show the version and exit

example:
  {_EXAMPLE}
"""

_VALUED = ("--order", "--atol", "--plot", "--animate")
_FLAGS = (
    ("--deg", "angles in degrees, in and out"),
    ("--json", "print JSON"),
    (
        "--fix",
        "replace a matrix by the nearest rotation and say how far it moved; refused for a "
        f"matrix farther than {FIX_LIMIT:g} from one (max |R^T R - I|) or with det <= 0",
    ),
)
_ORDER_HELP = "axis order of rpy terms: xyz = Rx Ry Rz (default), zyx = Rz Ry Rx"
_ATOL_HELP = (
    "tolerance of matrix terms: a rotation when max |R^T R - I| <= ATOL and det > 0, and "
    f"a bottom row within ATOL of (0 0 0 1) (default {ATOL:g})"
)
_PLOT_HELP = "draw the frame to an image file; the suffix gives the format (.png, .pdf, .svg, ...)"
_ANIMATE_HELP = "animate from the identity to the pose (.gif or .mp4)"


class _Parser(argparse.ArgumentParser):
    """argparse for the options of ``show``, with one-line errors and no exit."""

    def error(self, message: str) -> NoReturn:
        raise CliError(f"{message} (see posekit show --help)")


def _terms_help() -> str:
    import textwrap

    rows = [
        textwrap.fill(
            f"{t.usage if not t.counts else 'matrix m11 ... | matrix -':<28}{t.help}",
            width=80,
            initial_indent="  ",
            subsequent_indent=" " * 30,
        )
        for t in _TERMS.values()
    ]
    return (
        "terms (composed left to right, T = T1 T2 ...):\n"
        + "\n".join(rows)
        + "\n\nexamples:\n  posekit show transl 1 2 3 rpy 10 20 30 --deg\n"
        + "  posekit show eul 0.1 0.2 0.3 --json\n  posekit show matrix - --fix < pose.txt\n\n"
        + "exit status: 0 ok, 2 bad input, 1 a file or a plotting requirement is missing"
    )


def _show_parser() -> _Parser:
    p = _Parser(
        prog="posekit show",
        usage="posekit show [options] TERM [TERM ...]",
        description="Print a pose in every representation, with notes on singularities.",
        epilog=_terms_help(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
        allow_abbrev=False,
    )
    p.add_argument("terms", nargs="*", metavar="TERM", help="the pose, a chain of terms")
    for flag, explained in _FLAGS:
        p.add_argument(flag, action="store_true", help=explained)
    p.add_argument("--order", choices=("xyz", "zyx"), default="xyz", help=_ORDER_HELP)
    p.add_argument("--atol", default=str(ATOL), help=_ATOL_HELP)
    p.add_argument("--plot", metavar="FILE.png", help=_PLOT_HELP)
    p.add_argument("--animate", metavar="FILE.gif", help=_ANIMATE_HELP)
    return p


def _split(argv: list[str]) -> tuple[list[str], list[str]]:
    """Options (for argparse) and term tokens; negative numbers stay terms."""
    options: list[str] = []
    terms: list[str] = []
    i = 0
    while i < len(argv):
        token = argv[i]
        if token == "--":
            terms += _SEPARATORS.sub(" ", " ".join(argv[i + 1 :])).split()
            break
        if token in _VALUED and i + 1 < len(argv) and argv[i + 1] != "--":
            # (argparse reads "--atol=--" as an empty list: "--" is its own separator)
            options.append(f"{token}={argv[i + 1]}")
            i += 1
        elif token.startswith("--") or token == "-h":
            options.append(token)
        else:
            terms += _SEPARATORS.sub(" ", token).split()
        i += 1
    return options, terms


def _show(argv: list[str]) -> int:
    options, tokens = _split(argv)
    args = _show_parser().parse_args(options)
    o = _Options(deg=args.deg, order=args.order, fix=args.fix, atol=_tolerance(args.atol))
    plot = _picture_path("--plot", args.plot)
    animate = _picture_path("--animate", args.animate)
    chain = _parse(tokens)
    notes: list[str] = []
    T = _evaluate(chain, o, notes)
    r = report(T, _echo(chain, o), o.unit, o.atol, notes)
    print(as_json(r) if args.json else text(r))
    _pictures(T, plot, animate, r["pose"])
    return 0


def _tolerance(text: str) -> float:
    v = _number(text)
    if v is None or not (math.isfinite(v) and v >= 0.0):
        raise CliError(f"--atol: expected a finite number >= 0, got {_shown(text)}")
    return v


def _version() -> str:
    from . import __version__

    return __version__


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``posekit`` command with ``argv`` (default ``sys.argv[1:]``).

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after the program name.

    Returns
    -------
    int
        The exit status: 0 on success, 2 for bad input, 1 when a file cannot be written or
        a plotting requirement is missing. Messages go to standard error, one line each.

    Examples
    --------
    >>> main(["show", "rotx", "90", "--deg"])  # doctest: +NORMALIZE_WHITESPACE
    pose        rotx(90)
    angles      degrees
    matrix                 1           0           0           0
                           0           0          -1           0
                           0           1           0           0
                           0           0           0           1
    translation            0           0           0    (x y z)
    eul                  -90          90          90    (phi theta psi: Rz(phi) Ry(theta) Rz(psi))
    eul (flip)            90         -90         -90    (the other solution, theta <= 0)
    rpy xyz               90           0           0    (roll pitch yaw: Rx(roll) Ry(pitch) Rz(yaw))
    rpy zyx               90           0           0    (roll pitch yaw: Rz(yaw) Ry(pitch) Rx(roll))
    angvec                90           1           0           0    (theta, unit axis x y z)
    rotvec                90           0           0    (theta * axis)
    quat sxyz       0.707107    0.707107           0           0    (s x y z)
    quat xyzw       0.707107           0           0    0.707107    (x y z s)
    0
    """
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        if not args:
            raise CliError(f"no command given (posekit show TERM..., e.g. {_EXAMPLE})")
        if args[0] in ("-h", "--help"):
            print(_TOP_HELP, end="")
            return 0
        if args[0] == "--version":
            print(f"posekit {_version()}")
            return 0
        if args[0] != "show":
            raise CliError(
                f"unknown command {_shown(args[0])}; the command is show (posekit show TERM...)"
            )
        return _show(args[1:])
    except SystemExit as exc:  # argparse after --help
        return exc.code if isinstance(exc.code, int) else 0
    except BrokenPipeError:  # e.g. posekit show ... | head -1
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except (CliError, _EnvironmentProblem) as exc:
        text = "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(exc))
        print(f"posekit: error: {text}", file=sys.stderr)
        return 2 if isinstance(exc, CliError) else 1
