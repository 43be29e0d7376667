"""The ``posekit`` command: outputs, exit statuses and every error path.

Most tests drive ``posekit.cli.main(argv)`` in-process; a few run the installed console
script and ``python -m posekit`` in a subprocess. The hypothesis test feeds junk arguments
and junk standard input through ``main`` and requires exit status 0 or 2, a one-line message
for 2, and no exception.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import shutil
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path
from unittest import mock

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from matplotlib import animation
from PIL import Image

import posekit as pk
from posekit import cli
from posekit.cli import NEAR, main

DEG = math.pi / 180.0


def words(text: str) -> list[str]:
    return text.split()


def run(argv: list[str], stdin: str = "") -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with (
        mock.patch.object(sys, "stdin", io.StringIO(stdin)),
        contextlib.redirect_stdout(out),
        contextlib.redirect_stderr(err),
    ):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def show_json(*args: str, stdin: str = "") -> dict[str, object]:
    code, out, err = run(["show", "--json", *args], stdin)
    assert (code, err) == (0, "")
    return json.loads(out)


def matrix_of(*args: str, stdin: str = "") -> np.ndarray:
    return np.array(show_json(*args, stdin=stdin)["matrix"])


def failure(argv: list[str], stdin: str = "") -> str:
    """The one-line message of a run that must fail with exit status 2."""
    code, out, err = run(argv, stdin)
    assert code == 2
    assert out == ""
    assert err.startswith("posekit: error: ")
    assert err.endswith("\n")
    assert err.count("\n") == 1
    return err


# -- every representation of a pose -----------------------------------------------------------


def test_the_json_has_every_representation_in_degrees() -> None:
    r = show_json("transl", "1", "2", "3", "rpy", "10", "20", "30", "--deg")
    T = pk.transl(1, 2, 3) @ pk.rpy2tr(10, 20, 30, unit="deg")
    angle, axis = pk.tr2angvec(T, unit="deg")
    q = pk.r2q(T)
    expected = {
        "matrix": T,
        "translation": [1, 2, 3],
        "eul": pk.tr2eul(T, unit="deg"),
        "eul_flip": pk.tr2eul(T, flip=True, unit="deg"),
        "rpy_xyz": [10, 20, 30],
        "rpy_zyx": pk.tr2rpy(T, order="zyx", unit="deg"),
        "rotvec": angle * axis,
        "quat_sxyz": q,
        "quat_xyzw": [*q[1:], q[0]],
    }
    for key, value in expected.items():
        np.testing.assert_allclose(r[key], value, atol=1e-12, err_msg=key)
    av = r["angvec"]
    assert isinstance(av, dict)
    np.testing.assert_allclose([av["angle"], *av["axis"]], [angle, *axis], atol=1e-12)
    assert r["units"] == {"angle": "deg"}
    assert r["notes"] == []
    assert r["pose"] == "transl(1, 2, 3) * rpy(10, 20, 30; xyz)"


def test_the_text_shows_the_same_rows() -> None:
    code, out, err = run(["show", "transl", "1", "2", "3", "rpy", "10", "20", "30", "--deg"])
    assert (code, err) == (0, "")
    rows = {line[:12].strip(): line[12:].split("(")[0].split() for line in out.splitlines()}
    assert rows["pose"] == ["transl"]
    assert rows["angles"] == ["degrees"]
    assert rows["translation"] == ["1", "2", "3"]
    assert rows["rpy xyz"] == ["10", "20", "30"]
    T = pk.transl(1, 2, 3) @ pk.rpy2tr(10, 20, 30, unit="deg")
    e = pk.tr2eul(T, flip=True, unit="deg")
    np.testing.assert_allclose([float(v) for v in rows["eul (flip)"]], e, rtol=1e-5)
    for label in ("matrix", "eul", "rpy zyx", "angvec", "rotvec", "quat sxyz", "quat xyzw"):
        assert label in rows
    assert "note" not in rows


def test_the_rotation_vector_is_the_so3_log() -> None:
    r = show_json("angvec", "3", "1", "-2", "0.5")
    np.testing.assert_allclose(r["rotvec"], pk.trlog(pk.angvec2r(3, [1, -2, 0.5]), twist=True))
    assert show_json("rotx", "0.3")["units"] == {"angle": "rad"}


TERMS = [
    (["transl", "1", "-2", "3.5"], pk.transl(1, -2, 3.5)),
    (["rotx", "0.3"], pk.trotx(0.3)),
    (["roty", "-0.5"], pk.troty(-0.5)),
    (["rotz", "2"], pk.trotz(2.0)),
    (["rotx", "-90", "--deg"], pk.trotx(-90, unit="deg")),
    (["eul", "0.1", "0.2", "0.3"], pk.eul2tr(0.1, 0.2, 0.3)),
    (["rpy", "10", "20", "30", "--deg"], pk.rpy2tr(10, 20, 30, unit="deg")),
    (["rpy", "0.1", "0.2", "0.3", "--order", "zyx"], pk.rpy2tr(0.1, 0.2, 0.3, order="zyx")),
    (["--order=zyx", "rpy", "0.1", "0.2", "0.3"], pk.rpy2tr(0.1, 0.2, 0.3, order="zyx")),
    (["angvec", "90", "1", "1", "0", "--deg"], pk.angvec2tr(90, [1, 1, 0], unit="deg")),
    (["quat", "0.5", "0.5", "0.5", "0.5"], pk.q2tr([0.5, 0.5, 0.5, 0.5])),
    (["oa", "0", "1", "0", "1", "0", "0"], pk.oa2tr([0, 1, 0], [1, 0, 0])),
    (["matrix", *words("0 -1 0 1 0 0 0 0 1")], pk.trotz(90, unit="deg").round(15)),
    (["matrix", *words("1 0 0 4 0 1 0 5 0 0 1 6")], pk.transl(4, 5, 6)),
    (["matrix", *words("1 0 0 4 0 1 0 5 0 0 1 6 0 0 0 1")], pk.transl(4, 5, 6)),
    (["rotx", "-1e-3"], pk.trotx(-1e-3)),
    (["rotx", "-.5"], pk.trotx(-0.5)),
    (["rotx", "\u22120.5"], pk.trotx(-0.5)),  # a pasted Unicode minus
    (["ROTX", "0.5"], pk.trotx(0.5)),
    (["transl", "1,2,3"], pk.transl(1, 2, 3)),
    (["transl", "[1,", "2,", "3]"], pk.transl(1, 2, 3)),
    (["--", "rotx", "-1"], pk.trotx(-1.0)),
]


@pytest.mark.parametrize(("args", "T"), TERMS, ids=[" ".join(a) for a, _ in TERMS])
def test_each_term_makes_its_transform(args: list[str], T: np.ndarray) -> None:
    np.testing.assert_allclose(matrix_of(*args), T, atol=1e-15)


def test_negative_numbers_are_numbers_not_options() -> None:
    code, out, _ = run(["show", "rotx", "-90", "--deg"])
    assert code == 0
    assert "rotx(-90)" in out


def test_terms_compose_left_to_right() -> None:
    T = matrix_of("rotz", "90", "transl", "1", "0", "0", "rotx", "0.2", "--deg")
    np.testing.assert_allclose(
        T, pk.trotz(90, unit="deg") @ pk.transl(1, 0, 0) @ pk.trotx(0.2, unit="deg"), atol=1e-15
    )
    np.testing.assert_allclose(T[:3, 3], [0, 1, 0], atol=1e-15)


def test_a_quaternion_that_is_not_unit_is_normalised_and_said_so() -> None:
    r = show_json("quat", "2", "0", "0", "0")
    np.testing.assert_allclose(r["matrix"], np.eye(4))
    assert "quat: normalised (its norm was 2)" in r["notes"]
    huge = show_json("quat", "1e308", "1e308", "1e308", "1e308")
    np.testing.assert_allclose(huge["matrix"], pk.q2tr([1, 1, 1, 1]), atol=1e-15)
    assert "quat: normalised (its norm was > 1e308)" in huge["notes"]


STDIN = [
    "1 0 0\n0 0 -1\n0 1 0\n",
    "[[1. 0. 0.]\n [0. 0. -1.]\n [0. 1. 0.]]\n",
    "array([[1, 0, 0], [0, 0, -1], [0, 1, 0]])".replace("array", ""),
    "1, 0, 0; 0, 0, -1; 0, 1, 0",
]


@pytest.mark.parametrize("text", STDIN)
def test_matrix_from_standard_input(text: str) -> None:
    np.testing.assert_allclose(
        matrix_of("matrix", "-", stdin=text), pk.trotx(math.pi / 2), atol=1e-15
    )


def test_matrix_from_standard_input_composes_with_other_terms() -> None:
    T = matrix_of(
        "transl", "1", "2", "3", "matrix", "-", "rotx", "-90", "--deg", stdin="1 0 0 0 0 -1 0 1 0"
    )
    np.testing.assert_allclose(T, pk.transl(1, 2, 3), atol=1e-15)


# -- singularities --------------------------------------------------------------------------


def notes(*args: str) -> list[str]:
    r = show_json(*args)
    assert isinstance(r["notes"], list)
    return r["notes"]


def test_gimbal_lock_of_zyz_euler() -> None:
    assert notes("rotz", "0.3") == [
        "eul: at gimbal lock (theta = 0): only phi + psi is determined; phi = 0"
    ]
    assert notes("eul", "0.2", "3.141592653589793", "0.4")[0] == (
        "eul: at gimbal lock (theta = 180 deg): only phi - psi is determined; phi = 0"
    )


def test_gimbal_lock_of_rpy_in_both_orders() -> None:
    assert notes("roty", "90", "--deg") == [
        f"rpy {order}: at gimbal lock (pitch = +90 deg): only a combination of roll and yaw "
        "is determined; roll = 0"
        for order in ("xyz", "zyx")
    ]
    assert "pitch = -90 deg" in notes("rpy", "0.1", "-90", "0.2", "--deg")[0]


def test_near_a_singularity_the_distance_is_given() -> None:
    assert notes("eul", "0.1", "3e-7", "0.2") == [
        "eul: near gimbal lock, 3e-07 rad from theta = 0: phi and psi are ill-conditioned"
    ]
    near = notes("rpy", "1", "89.99999", "2", "--deg")
    assert near[0].startswith("rpy xyz: near gimbal lock, 1e-05 deg from pitch = +90 deg")
    assert "roll and yaw are ill-conditioned" in near[0]
    assert notes("eul", "0.1", f"{2 * NEAR}", "0.2") == []


def test_angle_axis_at_the_identity_and_at_180_degrees() -> None:
    assert "angvec: the identity: the axis is undetermined (given as 0 0 0)" in notes(
        "transl", "1", "2", "3"
    )
    assert "angvec: near the identity (angle 1e-07 rad): the axis is ill-conditioned" in notes(
        "angvec", "1e-7", "1", "2", "3"
    )
    at = notes("rotx", "180", "--deg")
    assert any(n.startswith("angvec: at 180 deg: the axis sign is arbitrary") for n in at)
    near = notes("angvec", f"{math.pi - 1e-7}", "0", "1", "1")
    assert any(n.startswith("angvec: near 180 deg (1e-07 rad from it)") for n in near)


# -- matrices that are not rotations ----------------------------------------------------------


def test_a_matrix_that_is_not_a_rotation_is_refused_with_its_error() -> None:
    msg = failure(["show", "matrix", *words("1.01 0 0 0 1 0 0 0 1")])
    assert "matrix: not a rotation: max |R^T R - I| = 0.0201, det = 1.01" in msg
    assert "use --fix" in msg
    reflection = failure(["show", "matrix", *words("1 0 0 0 1 0 0 0 -1")])
    assert "max |R^T R - I| = 0, det = -1" in reflection
    bottom = failure(["show", "matrix", *words("1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1")])
    assert "bottom row is (0, 0, 1, 1), not (0, 0, 0, 1)" in bottom


def test_fix_takes_the_nearest_rotation_and_says_so() -> None:
    values = words("0.7071 -0.7071 0 0.7071 0.7071 0 0 0 1")
    r = show_json("matrix", *values, "--fix")
    R = np.array(values, dtype=float).reshape(3, 3)
    np.testing.assert_allclose(r["matrix"], pk.r2t(pk.trnorm(R)), atol=1e-15)
    assert r["notes"][0].startswith("matrix: not a rotation: max |R^T R - I| = ")
    assert r["notes"][0].endswith("; replaced by the nearest rotation (--fix)")
    assert any(n.startswith("eul: at gimbal lock") for n in r["notes"])


def test_fix_of_a_rank_deficient_matrix_is_an_error() -> None:
    msg = failure(["show", "matrix", *["0"] * 9, "--fix"])
    assert "matrix: R: a matrix has rank below 2" in msg


# -- every error path -----------------------------------------------------------------------

ERRORS = [
    ([], "no command given (posekit show TERM..., e.g. posekit show rotx 30 --deg)"),
    (["list"], "unknown command 'list'; the command is show (posekit show TERM...)"),
    (["show"], "no term given (posekit show TERM..., e.g. posekit show rotx 30 --deg)"),
    (["show", "--deg"], "no term given"),
    (["show", "spin", "3"], "unknown term 'spin'; terms: transl, rotx, roty, rotz, eul, rpy"),
    (["show", "-x"], "unknown term '-x'"),
    (["show", "1", "2"], "expected a term before '1'; terms: transl"),
    (["show", "quat", "1", "2", "3"], "quat needs 4 numbers (quat s x y z), got 3"),
    (["show", "quat", "1", "2", "3", "rotx", "4"], "quat needs 4 numbers (quat s x y z), got 3"),
    (["show", "rotx"], "rotx needs 1 number (rotx a), got 0"),
    (["show", "rotx", "1", "2", "3"], "rotx needs 1 number (rotx a), got 3"),
    (["show", "transl", "1", "2", "3", "4"], "transl needs 3 numbers (transl x y z), got 4"),
    (["show", "rotx", "abc"], "rotx: expected a number, got 'abc' (rotx a)"),
    (["show", "eul", "1", "two", "3"], "eul: expected a number, got 'two' (eul phi theta psi)"),
    (["show", "rotx", "nan"], "rotx: expected a finite number, got 'nan' (rotx a)"),
    (["show", "rotx", "inf"], "rotx: expected a finite number, got 'inf' (rotx a)"),
    (["show", "transl", "1", "-inf", "0"], "transl: expected a finite number, got '-inf'"),
    (["show", "rotx", "1e999"], "rotx: expected a finite number, got '1e999'"),
    (["show", "quat", "0", "0", "0", "0"], "quat: q: expected a non-zero quaternion"),
    (["show", "angvec", "1", "0", "0", "0"], "angvec: v: expected a non-zero axis for a non-zero"),
    (["show", "oa", "1", "0", "0", "2", "0", "0"], "oa: o and a: expected non-parallel vectors"),
    (["show", "oa", "0", "0", "0", "1", "0", "0"], "oa: o: expected a non-zero vector"),
    (["show", "matrix"], "matrix needs 9, 12 or 16 numbers (matrix m11 m12 ... row by row, or"),
    (["show", "matrix", "1", "2", "3"], "matrix needs 9, 12 or 16 numbers"),
    (["show", "matrix", *["1"] * 10], "matrix needs 9, 12 or 16 numbers"),
    (["show", "matrix", *["1"] * 8, "x"], "matrix needs 9, 12 or 16 numbers"),
    (["show", "matrix", *["1"] * 8, "nan"], "matrix: expected a finite number, got 'nan'"),
    (["show", "transl", "1e308", "0", "0", "transl", "1e308", "0", "0"], "the pose overflows"),
    (["show", "rotx", "1", "--order", "abc"], "argument --order: invalid choice: 'abc'"),
    (["show", "rotx", "1", "--order"], "argument --order: expected one argument"),
    (["show", "rotx", "1", "--bogus"], "unrecognized arguments: --bogus (see posekit show --h"),
    (["show", "rotx", "1", "--de"], "unrecognized arguments: --de"),
    (["show", "rotx", "1", "--plot"], "argument --plot: expected one argument"),
    (["show", "rotx", "1", "--deg=1"], "argument --deg: ignored explicit argument '1'"),
    (["show", "rotx", "x" * 100], "rotx: expected a number, got 'xxxxxxxxxxxxxxxxxxxxxxxx"),
]


@pytest.mark.parametrize(("argv", "message"), ERRORS, ids=[" ".join(a) for a, _ in ERRORS])
def test_bad_input_is_one_line_and_exit_status_2(argv: list[str], message: str) -> None:
    assert message in failure(argv)


def test_long_words_are_cut_in_messages() -> None:
    assert len(failure(["show", "rotx", "x" * 1000])) < 120


@pytest.mark.parametrize(
    ("stdin", "message"),
    [
        ("", "matrix -: standard input is empty (matrix m11 m12 ... row by row, or matrix -)"),
        ("  \n\t ", "matrix -: standard input is empty"),
        ("1 0 0 0 1 0 0 0", "matrix needs 9, 12 or 16 numbers (matrix m11 m12 ... row by"),
        ("1 0 0 0 1 0 0 0 one", "matrix -: expected a number, got 'one'"),
        ("1 0 0 0 1 0 0 0 inf", "matrix -: expected a finite number, got 'inf'"),
        ("__import__('os')", "matrix -: expected a number, got '__import__'"),
    ],
)
def test_bad_standard_input(stdin: str, message: str) -> None:
    assert message in failure(["show", "matrix", "-"], stdin)


def test_unreadable_standard_input() -> None:
    class Broken(io.StringIO):
        def read(self, *args: object) -> str:
            raise OSError("reading is not allowed here")

    err = io.StringIO()
    with mock.patch.object(sys, "stdin", Broken()), contextlib.redirect_stderr(err):
        assert main(["show", "matrix", "-"]) == 2
    assert "matrix -: cannot read standard input (reading is not allowed here)" in err.getvalue()
    with mock.patch.object(sys, "stdin", None), contextlib.redirect_stderr(err):
        assert main(["show", "matrix", "-"]) == 2
    assert "matrix -: there is no standard input to read" in err.getvalue()


# -- help and version -----------------------------------------------------------------------


def test_help_and_version() -> None:
    code, out, err = run(["--help"])
    assert (code, err) == (0, "")
    assert out.startswith("usage: posekit [-h] [--version] show [options] TERM [TERM ...]")
    code, out, _ = run(["show", "--help"])
    assert code == 0
    assert out.startswith("usage: posekit show [options] TERM [TERM ...]")
    for usage in (
        "transl x y z",
        "rotx a",
        "eul phi theta psi",
        "rpy roll pitch yaw",
        "angvec theta x y z",
        "quat s x y z",
        "oa ox oy oz ax ay az",
        "matrix -",
    ):
        assert usage in out
    assert run(["show", "rotx", "1", "-h"])[0] == 0
    assert run(["--version"]) == (0, f"posekit {pk.__version__}\n", "")
    assert pk.__version__ == version("posekit")


# -- pictures -------------------------------------------------------------------------------


def test_plot_writes_a_png(tmp_path: Path) -> None:
    path = tmp_path / "pose.png"
    code, out, err = run(["show", "transl", "1", "0", "0", "rotz", "0.5", "--plot", str(path)])
    assert (code, err) == (0, "")
    assert out.startswith("pose")
    with Image.open(path) as im:
        assert np.asarray(im.convert("L"), dtype=float).std() > 10.0


def test_animate_writes_a_gif(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[dict[str, object]] = []
    real = cli.tranimate

    def fewer_frames(T: object, **kwargs: object) -> object:
        calls.append(kwargs)
        return real(T, **{**kwargs, "nframes": 3})  # type: ignore[arg-type]

    monkeypatch.setattr(cli, "tranimate", fewer_frames)
    path = tmp_path / "pose.gif"
    code, _, err = run(["show", "roty", "1", "--animate", str(path)])
    assert (code, err) == (0, "")
    assert calls[0]["movie"] == str(path)
    with Image.open(path) as im:
        assert im.n_frames == 3
        assert np.asarray(im.convert("L"), dtype=float).std() > 10.0


def test_picture_errors(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def status(*args: str) -> tuple[int, str]:
        code, _, err = run(["show", "rotx", "1", *args])
        assert err.count("\n") == 1
        return code, err

    code, err = status("--animate", str(tmp_path / "a.png"))
    assert code == 2
    assert "--animate: movie: expected a file name ending in .gif or .mp4" in err
    code, err = status("--plot", str(tmp_path / "a.notaformat"))
    assert code == 2
    assert "--plot: Format 'notaformat' is not supported" in err
    code, err = status("--plot", str(tmp_path / "missing" / "a.png"))
    assert code == 1
    assert "--plot: cannot write" in err
    monkeypatch.setattr(animation.writers, "is_available", lambda name: False)
    code, err = status("--animate", str(tmp_path / "a.mp4"))
    assert code == 1
    assert "needs ffmpeg" in err


# -- junk -----------------------------------------------------------------------------------

WORDS = [
    "transl",
    "rotx",
    "roty",
    "rotz",
    "eul",
    "rpy",
    "angvec",
    "quat",
    "oa",
    "matrix",
    "-",
    "--",
    "--deg",
    "--json",
    "--fix",
    "--order",
    "xyz",
    "zyx",
    "--order=zyx",
    "-h",
    "show",
    "nan",
    "inf",
    "-inf",
    "1e999",
    "0",
    "1",
    "-1",
    "0.5",
    ",",
    "[",
    "]",
]
TOKENS = st.one_of(
    st.sampled_from(WORDS),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-400, 400).map(str),
    st.text(max_size=8),
).filter(lambda t: not t.startswith(("--plot", "--animate")))


@given(
    argv=st.one_of(
        st.lists(TOKENS, max_size=14).map(lambda a: ["show", *a]), st.lists(TOKENS, max_size=4)
    ),
    stdin=st.one_of(st.text(max_size=40), st.lists(TOKENS, max_size=17).map(" ".join)),
)
def test_junk_arguments_exit_0_or_2_without_a_traceback(argv: list[str], stdin: str) -> None:
    code, out, err = run(argv, stdin)
    assert code in (0, 2)
    if code == 2:
        assert err.startswith("posekit: error: ")
        assert err.count("\n") == 1
    else:
        assert err == ""
        assert out


# -- the installed command ------------------------------------------------------------------


def installed() -> str:
    path = shutil.which("posekit", path=str(Path(sys.executable).parent))
    assert path is not None, "the posekit console script is not installed next to python"
    return path


def test_python_dash_m_posekit() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "posekit", "show", "rotx", "-90", "--deg"],
        capture_output=True,
        text=True,
    )
    assert (done.returncode, done.stderr) == (0, "")
    assert done.stdout.startswith("pose        rotx(-90)\n")


def test_the_console_script_outputs_and_fails_cleanly() -> None:
    exe = installed()
    ok = subprocess.run(
        [exe, "show", "matrix", "-", "--json"],
        input="0 -1 0 1 0 0 0 0 1",
        capture_output=True,
        text=True,
    )
    assert ok.returncode == 0
    np.testing.assert_allclose(json.loads(ok.stdout)["rpy_xyz"], [0, 0, math.pi / 2])
    bad = subprocess.run([exe, "show", "quat", "1", "2", "3"], capture_output=True, text=True)
    assert bad.returncode == 2
    assert bad.stdout == ""
    assert bad.stderr == "posekit: error: quat needs 4 numbers (quat s x y z), got 3\n"
    empty = subprocess.run([exe, "show", "matrix", "-"], input="", capture_output=True, text=True)
    assert empty.returncode == 2
    assert "Traceback" not in empty.stderr
    assert empty.stderr.count("\n") == 1
