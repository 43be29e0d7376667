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
import re
import shutil
import subprocess
import sys
import tracemalloc
from importlib.metadata import version
from pathlib import Path
from unittest import mock

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from matplotlib import animation
from PIL import Image

import posekit as pk
from posekit import cli
from posekit.cli import NEAR, main
from posekit.plot import FrameArtists
from strategies import transforms

DEG = math.pi / 180.0


def words(text: str) -> list[str]:
    return text.split()


def fmt(a: np.ndarray) -> list[str]:
    """The numbers of ``a``, row by row, each to full precision."""
    return [repr(float(x)) for x in np.ravel(a)]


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


# -- the printed numbers ---------------------------------------------------------------------


def table(out: str) -> list[tuple[str, list[tuple[int, str]]]]:
    """The rows of numbers of a text report: label, and each number with the column it ends at."""
    rows = []
    for line in out.splitlines()[2:]:
        label, rest = line[:12].strip(), line[12:].split("    (")[0]
        if label == "note":
            break
        cells = [(m.end() + 12, m.group()) for m in re.finditer(r"\S+", rest)]
        rows.append((label, cells))
    return rows


def matrix_block(out: str) -> str:
    lines = out.splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("matrix "))
    return "\n".join(lines[k : k + 4])


MAGNITUDES = st.builds(
    lambda m, e: m * 10.0**e, st.floats(-10.0, 10.0), st.integers(-320, 300)
) | st.sampled_from([0.0, -0.0, -1234567.5, 1e-14, -9.99999e-15, 5e-324, -1.7e308 / 3])
ANGLES_DEG = st.floats(-720.0, 720.0) | st.sampled_from(
    [179.9999999, -179.9999999, 90.0000001, 1e-9, -1e-300, 180.0]
)


@settings(max_examples=150, deadline=None)
@given(t=st.tuples(MAGNITUDES, MAGNITUDES, MAGNITUDES), a=ANGLES_DEG, axis=st.sampled_from("xyz"))
def test_columns_are_aligned_and_never_run_together(
    t: tuple[float, float, float], a: float, axis: str
) -> None:
    code, out, err = run(["show", "transl", *map(repr, t), f"rot{axis}", repr(a), "--deg"])
    assert (code, err) == (0, "")
    rows = table(out)
    assert [len(cells) for _, cells in rows] == [4] * 4 + [3] * 5 + [4] + [3] + [4, 4]
    ends = [end for end, _ in max((cells for _, cells in rows), key=len)]
    for label, cells in rows:
        assert [end for end, _ in cells] == ends[: len(cells)], label  # right-aligned columns
        for _, cell in cells:
            float(cell)  # one number per cell: nothing ran together
    for line in out.splitlines()[2:15]:
        assert line[11] == " "  # the label column ends in a space
        assert not re.search(r"\d-", line), line  # as -1-1.74533e-09 ran together


def test_columns_of_the_reported_cases_are_apart() -> None:
    for argv in (["rotx", "179.9999999", "--deg"], ["transl", "-1234567.5", "0", "0"]):
        _, out, _ = run(["show", *argv])
        assert "-1-1.7" not in out
        assert "0-1.23" not in out
        assert [len(cells) for _, cells in table(out)[:4]] == [4, 4, 4, 4]
    _, out, _ = run(["show", "transl", "-1234567.5", "0", "0"])
    assert "-1234567.5" in matrix_block(out)  # all of it: the matrix has 9 digits


@settings(max_examples=120, deadline=None)
@given(T=transforms(), scale=st.sampled_from([1.0, 1e-9, 1e4, 1e9]))
@example(T=pk.q2tr([1, 0, 3.06411908e-190, -9.56222863e-201]), scale=1.0)  # axis of 6e-190 rad
def test_the_printed_matrix_pasted_back_is_the_same_pose(T: np.ndarray, scale: float) -> None:
    T = T.copy()
    T[:3, 3] *= scale
    code, out, err = run(["show", "matrix", *fmt(T)])
    assert (code, err) == (0, "")
    block = matrix_block(out)
    code, again, err = run(["show", "matrix", "-"], stdin=block)
    assert (code, err) == (0, "")
    assert matrix_block(again).split() == block.split()  # the same numbers, as printed
    pasted = np.array(show_json("matrix", "-", stdin=block)["matrix"])
    np.testing.assert_allclose(pasted[:3, :3], T[:3, :3], atol=6e-9)
    np.testing.assert_allclose(pasted[:3, 3], T[:3, 3], rtol=6e-9, atol=1e-14)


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


def test_fix_takes_the_nearest_rotation_and_says_how_far_it_moved() -> None:
    values = words("0.7071 -0.7071 0 0.7071 0.7071 0 0 0 1")
    r = show_json("matrix", *values, "--fix")
    R = np.array(values, dtype=float).reshape(3, 3)
    np.testing.assert_allclose(r["matrix"], pk.r2t(pk.trnorm(R)), atol=1e-15)
    moved = np.abs(pk.trnorm(R) - R).max()
    assert r["notes"][0] == f"matrix: fixed: moved by {moved:.2g} to the nearest rotation (--fix)"
    assert any(n.startswith("eul: at gimbal lock") for n in r["notes"])


def test_fix_also_fixes_a_matrix_within_the_tolerance_but_not_an_exact_one() -> None:
    R = pk.rotx(0.3) * (1 + 2e-7)
    r = show_json("matrix", *fmt(R), "--fix")
    np.testing.assert_allclose(r["matrix"], pk.r2t(pk.trnorm(R)), atol=1e-15)
    moved = np.abs(pk.trnorm(R) - R).max()
    assert 1e-7 < moved < 3e-7
    assert r["notes"][0] == f"matrix: fixed: moved by {moved:.2g} to the nearest rotation (--fix)"
    exact = show_json("matrix", *fmt(pk.rotx(0.3)), "--fix")
    assert exact["matrix"] == pk.r2t(pk.rotx(0.3)).tolist()
    assert not any(n.startswith("matrix") for n in exact["notes"])


FAR = [
    ("0 0 0 0 0 0 0 0 0", "max |R^T R - I| = 1, det = 0"),
    ("1 0 0 0 1 0 0 0 -1", "max |R^T R - I| = 0, det = -1"),  # a reflection
    ("-1 0 0 0 -1 0 0 0 -1", "max |R^T R - I| = 0, det = -1"),  # -I is not "fixed" into I
    ("1.05 0 0 0 1 0 0 0 1", "max |R^T R - I| = 0.103, det = 1.05"),
    ("1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1", "bottom row is (0, 0, 1, 1), not (0, 0, 0, 1)"),
]


@pytest.mark.parametrize(("matrix", "problem"), FAR, ids=[m for m, _ in FAR])
def test_fix_refuses_a_reflection_or_a_matrix_far_from_a_rotation(
    matrix: str, problem: str
) -> None:
    msg = failure(["show", "matrix", *words(matrix), "--fix"])
    assert f"matrix: {problem}" in msg or f"matrix: not a rotation: {problem}" in msg
    assert "--fix takes the nearest rotation only of a matrix within 0.1 of one" in msg


def test_fix_takes_a_matrix_just_within_its_limit() -> None:
    r = show_json("matrix", *words("1.04 0 0 0 1 0 0 0 1"), "--fix")  # 1.04^2 - 1 = 0.0816
    np.testing.assert_allclose(r["matrix"], np.eye(4), atol=1e-15)
    assert r["notes"][0] == "matrix: fixed: moved by 0.04 to the nearest rotation (--fix)"


def test_atol_is_the_tolerance_of_matrix_terms() -> None:
    off = pk.rotx(0.3) * (1 + 2e-7)  # max |R^T R - I| = 4e-7
    r = show_json("matrix", *fmt(off))
    assert r["matrix"] == pk.r2t(off).tolist()  # within the default 2e-6: taken as given
    assert not any(n.startswith("matrix") for n in r["notes"])
    assert "max |R^T R - I| = 4e-07" in failure(["show", "matrix", *fmt(off), "--atol", "1e-7"])
    values = words("0.7071 -0.7071 0 0.7071 0.7071 0 0 0 1")  # max |R^T R - I| = 1.9e-5
    msg = failure(["show", "matrix", *values])
    assert "max |R^T R - I| = 1.92e-05" in msg
    assert "(use --fix for the nearest rotation, or --atol)" in msg
    r = show_json("matrix", *values, "--atol", "1e-4")
    R = np.array(values, dtype=float).reshape(3, 3)
    assert r["matrix"] == pk.r2t(R).tolist()  # shown as given, angles of the nearest rotation
    np.testing.assert_allclose(r["rpy_xyz"], [0, 0, math.pi / 4], atol=1e-15)
    np.testing.assert_allclose(r["quat_sxyz"], pk.r2q(pk.trnorm(R)), atol=1e-15)
    assert r["notes"][0] == (
        "matrix: max |R^T R - I| = 1.9e-05 is within --atol 0.0001 but not 2e-06: "
        "the angles and the quaternion are those of the nearest rotation"
    )


def test_atol_is_the_tolerance_of_the_bottom_row_too() -> None:
    values = words("1 0 0 4 0 1 0 5 0 0 1 6 0 0 1e-5 1")
    assert "bottom row is (0, 0, 1e-05, 1)" in failure(["show", "matrix", *values])
    r = show_json("matrix", *values, "--atol", "1e-4")
    assert r["matrix"] == pk.transl(4, 5, 6).tolist()


@pytest.mark.parametrize("value", ["-1", "nan", "inf", "abc", ""])
def test_atol_must_be_a_finite_number_at_least_0(value: str) -> None:
    msg = failure(["show", "rotx", "1", "--atol", value])
    assert f"--atol: expected a finite number >= 0, got {value!r}" in msg


def test_twelve_numbers_are_R_t_row_by_row_and_a_refusal_hints_at_it() -> None:
    R, t = pk.rotz(0.4), [1.0, 2.0, 3.0]
    kitti = np.hstack((R, np.array(t)[:, None])).ravel()  # [R t] row by row
    np.testing.assert_allclose(matrix_of("matrix", *fmt(kitti)), pk.transl(t) @ pk.r2t(R))
    r_then_t = [*fmt(R), "1", "2", "3"]
    msg = failure(["show", "matrix", *r_then_t])
    assert "the first 9 numbers form a rotation, but 12 numbers are read as [R t] row by row" in msg
    assert "KITTI's 3x4" in msg
    assert "KITTI" not in failure(["show", "matrix", *["2"] * 12])
    assert "KITTI's 3x4" in failure(["show", "matrix", *r_then_t, "--fix"])
    _, out, _ = run(["show", "--help"])
    assert "[R t] (3x4, r11 r12 r13 t1 r21 ... t3, as KITTI)" in " ".join(out.split())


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
    (
        ["show", "matrix"],
        "matrix needs 9, 12 or 16 numbers (matrix m11 m12 ... row by row (12 numbers: [R t], "
        "KITTI's 3x4), or matrix -), got 0",
    ),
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
        ("", "matrix -: standard input is empty (matrix m11 m12 ... row by row (12 numbers"),
        ("  \n\t ", "matrix -: standard input is empty"),
        ("1 0 0 0 1 0 0 0", "matrix needs 9, 12 or 16 numbers (matrix m11 m12 ... row by"),
        ("1 0 0 0 1 0 0 0 one", "matrix -: expected a number, got 'one'"),
        ("1 0 0 0 1 0 0 0 inf", "matrix -: expected a finite number, got 'inf'"),
        ("__import__('os')", "matrix -: expected a number, got '__import__'"),
        (" ".join(["1"] * 17), "matrix needs 9, 12 or 16 numbers (matrix m11"),
        (" ".join(["1"] * 17), "), got more than 16"),
        ("1 " * 20 + "one", "), got more than 16"),
        ("1 " * 16 + "one", "matrix -: expected a number, got 'one'"),
        ("matrix matrix 1", "matrix -: expected a number, got 'matrix'"),
        ("1" * 5000, "matrix -: expected a number, got '1111111111"),
    ],
)
def test_bad_standard_input(stdin: str, message: str) -> None:
    assert message in failure(["show", "matrix", "-"], stdin)


def test_the_commands_own_matrix_label_may_come_along_on_standard_input() -> None:
    _, out, _ = run(["show", "rotx", "30", "transl", "1", "2", "3", "--deg"])
    block = "\n".join(out.splitlines()[2:6])
    assert block.startswith("matrix ")
    np.testing.assert_allclose(
        matrix_of("matrix", "-", stdin=block),
        pk.trotx(30, unit="deg") @ pk.transl(1, 2, 3),
        atol=5e-9,
    )


def test_large_standard_input_is_refused_in_bounded_memory() -> None:
    stdin = io.StringIO("1 " * 4_000_000)  # 8 MB: converted whole, it took half a gigabyte
    err = io.StringIO()
    tracemalloc.start()
    try:
        with mock.patch.object(sys, "stdin", stdin), contextlib.redirect_stderr(err):
            code = main(["show", "matrix", "-"])
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert code == 2
    assert "), got more than 16" in err.getvalue()
    assert peak < 1_000_000
    assert stdin.tell() < 10_000  # it stopped reading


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


def test_plot_writes_a_png_and_says_so(tmp_path: Path) -> None:
    path = tmp_path / "pose.png"
    code, out, err = run(["show", "transl", "1", "0", "0", "rotz", "0.5", "--plot", str(path)])
    assert (code, err) == (0, f"posekit: wrote {path} (picture)\n")
    assert out.startswith("pose")
    with Image.open(path) as im:
        assert np.asarray(im.convert("L"), dtype=float).std() > 10.0


def test_plot_keeps_the_name_given_and_its_suffix_gives_the_format(tmp_path: Path) -> None:
    path = tmp_path / "pose.v1.PDF"
    code, _, err = run(["show", "rotx", "1", "--plot", str(path)])
    assert (code, err) == (0, f"posekit: wrote {path} (picture)\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pose.v1.PDF"]
    assert path.read_bytes().startswith(b"%PDF")


def drawn_by_the_command(monkeypatch: pytest.MonkeyPatch, *args: str) -> list[FrameArtists]:
    drawn: list[FrameArtists] = []
    real = cli.trplot

    def recording(*a: object, **k: object) -> FrameArtists:
        drawn.append(real(*a, **k))  # type: ignore[arg-type]
        return drawn[-1]

    monkeypatch.setattr(cli, "trplot", recording)
    code, _, err = run(["show", *args])
    assert code == 0
    assert err.startswith("posekit: wrote ")
    return drawn


def test_the_picture_is_titled_with_the_chain_and_fits_a_far_frame(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    world, pose = drawn_by_the_command(
        monkeypatch, "transl", "100", "0", "0", "--plot", str(tmp_path / "far.png")
    )
    assert pose.ax.get_title() == "transl(100, 0, 0)"
    for drawn, origin in ((world, [0, 0, 0]), (pose, [100, 0, 0])):
        shafts = [np.asarray(c._segments3d)[0] for c in drawn.axes]  # type: ignore[attr-defined]
        for i, (start, tip) in enumerate(shafts):
            np.testing.assert_allclose(start, origin)
            np.testing.assert_allclose(tip - start, 20.0 * np.eye(3)[i])  # a fifth of 100
    lo = np.array([pose.ax.get_xlim()[0], pose.ax.get_ylim()[0], pose.ax.get_zlim()[0]])
    hi = np.array([pose.ax.get_xlim()[1], pose.ax.get_ylim()[1], pose.ax.get_zlim()[1]])
    assert np.all(lo < 0)
    assert np.all(hi > [100, 20, 20])


def test_a_long_chain_title_is_cut(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    chain = ["rotx", "0.1"] * 20
    (_, pose) = drawn_by_the_command(monkeypatch, *chain, "--plot", str(tmp_path / "a.png"))
    assert pose.ax.get_title().startswith("rotx(0.1) * rotx(0.1) * ")
    assert pose.ax.get_title().endswith("...")
    assert len(pose.ax.get_title()) == 60


def test_animate_writes_a_gif_and_says_so(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[dict[str, object]] = []
    real = cli.tranimate

    def fewer_frames(T: object, **kwargs: object) -> object:
        calls.append(kwargs)
        return real(T, **{**kwargs, "nframes": 3})  # type: ignore[arg-type]

    monkeypatch.setattr(cli, "tranimate", fewer_frames)
    path = tmp_path / "pose.gif"
    code, _, err = run(["show", "roty", "1", "--animate", str(path)])
    assert (code, err) == (0, f"posekit: wrote {path} (animation)\n")
    assert calls[0]["movie"] == str(path)
    with Image.open(path) as im:
        assert im.n_frames == 3
        assert np.asarray(im.convert("L"), dtype=float).std() > 10.0


def bad_picture_names(tmp_path: Path) -> list[tuple[str, str, str]]:
    return [
        ("--plot", "", "--plot: expected a file name such as pose.png, got ''"),
        ("--animate", " ", "--animate: expected a file name such as pose.gif, got ' '"),
        ("--plot", str(tmp_path), f"--plot: {str(tmp_path)!r} is a directory; expected a file"),
        ("--animate", str(tmp_path), f"--animate: {str(tmp_path)!r} is a directory"),
        ("--plot", str(tmp_path / "pose"), "--plot: expected a file name ending in one of .eps"),
        ("--plot", str(tmp_path / "pose"), "(no suffix)"),
        ("--plot", str(tmp_path / "a.notaformat"), "(suffix '.notaformat')"),
        ("--animate", str(tmp_path / "a.png"), "--animate: expected a file name ending in one of"),
        ("--animate", str(tmp_path / "gif"), ".gif .mp4, got"),
    ]


def test_a_picture_name_that_is_empty_a_directory_or_without_a_format_is_refused(
    tmp_path: Path,
) -> None:
    for option, name, message in bad_picture_names(tmp_path):
        assert message in failure(["show", "rotx", "1", option, name])
        assert message in failure(["show", "rotx", "1", f"{option}={name}"])
    assert list(tmp_path.iterdir()) == []


def test_pictures_that_cannot_be_written(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def status(*args: str) -> tuple[int, str]:
        code, _, err = run(["show", "rotx", "1", *args])
        assert err.count("\n") == 1
        return code, err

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
    "--atol",
    "1e-3",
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


@pytest.mark.parametrize("option", ["--atol", "--order", "--plot", "--animate"])
def test_an_option_before_the_separator_lacks_its_value(option: str) -> None:
    """``--atol --`` (found by the test below): the option's one-line error, not a
    traceback (argparse read "--atol=--" as an empty list)."""
    code, out, err = run(["show", option, "--", "rpy", "1", "2", "3"])
    assert code == 2
    assert out == ""
    assert (
        err
        == f"posekit: error: argument {option}: expected one argument (see posekit show --help)\n"
    )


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
