"""``trprint``: reference texts, and the printed numbers parse back to the pose.

The parser and the rebuild of the rotation from the printed numbers are independent of
posekit (closed forms from ``strategies``), so a wrong convention in the printed text shows.
"""

from __future__ import annotations

import io
import math
import re

import numpy as np
import pytest
from hypothesis import given

import posekit as pk
from strategies import quat_matrix, rodrigues, rpy_xyz, rpy_zyx, transforms, zyz

ORIENTS = ("rpy/xyz", "rpy/zyx", "eul", "angvec", "quat")
NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
#: Enough digits to round-trip a float64 exactly.
FULL = "{:.17g}"


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(2718)


def random_transforms(rng: np.random.Generator, n: int) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    T = np.zeros((n, 4, 4))
    T[:, :3, :3] = [quat_matrix(x) for x in q]
    T[:, :3, 3] = rng.uniform(-5, 5, size=(n, 3))
    T[:, 3, 3] = 1.0
    return T


def _nums(text: str) -> list[float]:
    return [float(x) for x in re.findall(NUM, text)]


_ORIENT_RE = {
    "rpy/xyz": rf"rpy/xyz = \(({NUM}), ({NUM}), ({NUM})\) (rad|deg)",
    "rpy/zyx": rf"rpy/zyx = \(({NUM}), ({NUM}), ({NUM})\) (rad|deg)",
    "eul": rf"eul = \(({NUM}), ({NUM}), ({NUM})\) (rad|deg)",
    "angvec": rf"angvec = \(({NUM}) (rad|deg) \| ({NUM}), ({NUM}), ({NUM})\)",
    "quat": rf"quat = \(({NUM}), ({NUM}), ({NUM}), ({NUM})\)",
}


def parse(line: str, orient: str) -> tuple[np.ndarray | None, np.ndarray]:
    """The translation (or None) and the rotation that one printed line describes."""
    m = re.fullmatch(rf"(?:t = \(({NUM}), ({NUM}), ({NUM})\); )?{_ORIENT_RE[orient]}", line)
    assert m is not None, f"unexpected text {line!r}"
    g = m.groups()
    t = None if g[0] is None else np.array([float(x) for x in g[:3]])
    rest = g[3:]
    if orient == "quat":
        return t, quat_matrix([float(x) for x in rest])
    if orient == "angvec":
        f = math.pi / 180 if rest[1] == "deg" else 1.0
        axis = [float(x) for x in rest[2:]]
        theta = float(rest[0]) * f
        return t, (np.eye(3) if theta == 0.0 else rodrigues(theta, axis))
    f = math.pi / 180 if rest[3] == "deg" else 1.0
    a, b, c = (float(x) * f for x in rest[:3])
    build = {"rpy/xyz": rpy_xyz, "rpy/zyx": rpy_zyx, "eul": zyz}[orient]
    return t, build(a, b, c)


# -- reference texts ---------------------------------------------------------------------


def test_reference_rpy_deg() -> None:
    T = pk.transl(1, 2, 3) @ pk.rpy2tr(10, 20, 30, unit="deg")
    assert pk.trprint(T, unit="deg", file=None) == "t = (1, 2, 3); rpy/xyz = (10, 20, 30) deg"


@pytest.mark.parametrize(
    ("T", "kwargs", "text"),
    [
        (np.eye(3), {}, "rpy/xyz = (0, 0, 0) rad"),
        (np.eye(4), {"orient": "quat"}, "t = (0, 0, 0); quat = (1, 0, 0, 0)"),
        (np.eye(3), {"orient": "angvec"}, "angvec = (0 rad | 0, 0, 0)"),
        (np.eye(3), {"orient": "eul", "unit": "deg"}, "eul = (0, 0, 0) deg"),
        (pk.eul2r(0.1, 0.2, 0.3), {"orient": "eul"}, "eul = (0.1, 0.2, 0.3) rad"),
        (
            pk.rpy2r(0.1, 0.2, 0.3, order="zyx"),
            {"orient": "rpy/zyx"},
            "rpy/zyx = (0.1, 0.2, 0.3) rad",
        ),
        (
            pk.roty(90, unit="deg"),
            {"orient": "angvec", "unit": "deg"},
            "angvec = (90 deg | 0, 1, 0)",
        ),
        (pk.rotz(90, unit="deg"), {"orient": "quat"}, "quat = (0.7071, 0, 0, 0.7071)"),
        (
            pk.transl(1, -2, 0.5),
            {"fmt": "{:.2f}"},
            "t = (1.00, -2.00, 0.50); rpy/xyz = (0.00, 0.00, 0.00) rad",
        ),
        (
            pk.transl(1, 2, 3) @ pk.rpy2tr(10, 20, 30, unit="deg"),
            {"orient": "angvec", "unit": "deg", "fmt": "{:.3f}"},
            "t = (1.000, 2.000, 3.000); angvec = (38.630 deg | 0.386, 0.438, 0.812)",
        ),
        (
            pk.transl(1, 2, 3) @ pk.rpy2tr(10, 20, 30, unit="deg"),
            {"orient": "rpy/xyz", "unit": "deg", "fmt": "{:+.1e}"},
            "t = (+1.0e+00, +2.0e+00, +3.0e+00); rpy/xyz = (+1.0e+01, +2.0e+01, +3.0e+01) deg",
        ),
        (pk.rotx(0.5), {"fmt": "{:7.3f}"}, "rpy/xyz = (  0.500,   0.000,   0.000) rad"),
        ([[1, 0, 0], [0, 1, 0], [0, 0, 1]], {}, "rpy/xyz = (0, 0, 0) rad"),
    ],
)
def test_reference_texts(T: object, kwargs: dict[str, str], text: str) -> None:
    assert pk.trprint(T, **kwargs, file=None) == text


def test_no_negative_zero() -> None:
    T = pk.transl(-0.0, 0.0, -0.0) @ pk.r2t(pk.rotx(-0.0))
    for orient in ORIENTS:
        assert "-0" not in pk.trprint(T, orient=orient, file=None), orient
        assert "-0" not in pk.trprint(T, orient=orient, fmt="{:.3f}", file=None), orient


# -- parse back ----------------------------------------------------------------------------


@pytest.mark.parametrize("unit", ["rad", "deg"])
@pytest.mark.parametrize("orient", ORIENTS)
def test_full_precision_parses_back_to_the_pose(
    orient: str, unit: str, rng: np.random.Generator
) -> None:
    T = random_transforms(rng, 20)
    for k in range(20):
        t, R = parse(pk.trprint(T[k], orient=orient, unit=unit, fmt=FULL, file=None), orient)
        assert t is not None
        np.testing.assert_array_equal(t, T[k, :3, 3])
        np.testing.assert_allclose(R, T[k, :3, :3], rtol=0, atol=4e-15)
        t3, R3 = parse(
            pk.trprint(T[k, :3, :3], orient=orient, unit=unit, fmt=FULL, file=None), orient
        )
        assert t3 is None
        np.testing.assert_array_equal(R3, R)


@pytest.mark.parametrize("orient", ORIENTS)
def test_default_format_parses_back_within_its_precision(
    orient: str, rng: np.random.Generator
) -> None:
    """Each default ``{:.4g}`` number is the exact value rounded to 4 significant digits."""
    T = random_transforms(rng, 20)
    for k in range(20):
        short = pk.trprint(T[k], orient=orient, file=None)
        full = pk.trprint(T[k], orient=orient, fmt=FULL, file=None)
        assert _nums(short) == [float(f"{x:.4g}") for x in _nums(full)]
        t, R = parse(short, orient)
        np.testing.assert_allclose(t, T[k, :3, 3], rtol=5e-4, atol=0)
        np.testing.assert_allclose(R, T[k, :3, :3], rtol=0, atol=3e-3)


@given(transforms())
def test_property_parses_back(T: np.ndarray) -> None:
    for orient in ORIENTS:
        t, R = parse(pk.trprint(T, orient=orient, fmt=FULL, file=None), orient)
        np.testing.assert_array_equal(t, T[:3, 3])
        np.testing.assert_allclose(R, T[:3, :3], rtol=0, atol=4e-15)


# -- units, 3x3 against 4x4, batches ---------------------------------------------------------


@pytest.mark.parametrize("orient", ORIENTS)
def test_units(orient: str, rng: np.random.Generator) -> None:
    T = random_transforms(rng, 10)
    for k in range(10):
        rad = pk.trprint(T[k], orient=orient, unit="rad", fmt=FULL, file=None)
        deg = pk.trprint(T[k], orient=orient, unit="deg", fmt=FULL, file=None)
        assert ("rad" in rad, "deg" in deg) == (orient != "quat", orient != "quat")
        r, d = np.array(_nums(rad)), np.array(_nums(deg))
        angles = {"rpy/xyz": slice(3, 6), "rpy/zyx": slice(3, 6), "eul": slice(3, 6)}.get(
            orient, slice(3, 4) if orient == "angvec" else slice(0, 0)
        )
        np.testing.assert_allclose(d[angles], np.degrees(r[angles]), rtol=1e-15, atol=0)
        keep = np.ones(len(r), dtype=bool)
        keep[angles] = False
        np.testing.assert_array_equal(d[keep], r[keep])


@pytest.mark.parametrize("orient", ORIENTS)
def test_4x4_is_translation_then_the_3x3_text(orient: str, rng: np.random.Generator) -> None:
    T = random_transforms(rng, 1)[0]
    t = ", ".join(f"{x:.4g}" for x in T[:3, 3])
    assert pk.trprint(T, orient=orient, file=None) == f"t = ({t}); " + pk.trprint(
        T[:3, :3], orient=orient, file=None
    )


@pytest.mark.parametrize("orient", ORIENTS)
def test_batch_gives_one_line_per_pose_in_c_order(orient: str, rng: np.random.Generator) -> None:
    T = random_transforms(rng, 6).reshape(2, 3, 4, 4)
    lines = pk.trprint(T, orient=orient, file=None).split("\n")
    assert len(lines) == 6
    expected = [pk.trprint(T[i, j], orient=orient, file=None) for i in range(2) for j in range(3)]
    assert lines == expected
    lines3 = pk.trprint(T[..., :3, :3], orient=orient, unit="deg", file=None).split("\n")
    assert lines3 == [
        pk.trprint(T[i, j, :3, :3], orient=orient, unit="deg", file=None)
        for i in range(2)
        for j in range(3)
    ]
    assert pk.trprint(T[:1, :1], orient=orient, file=None) == expected[0]


def test_empty_batch_prints_nothing() -> None:
    assert pk.trprint(np.zeros((0, 4, 4)), file=None) == ""
    assert pk.trprint(np.zeros((0, 3, 3)), orient="quat", file=None) == ""


def test_fmt_that_shows_no_number_is_refused() -> None:
    with pytest.raises(ValueError, match="fmt: expected a format string that shows the number"):
        pk.trprint(np.eye(4), fmt="abc", file=None)


def test_trprint_prints_to_standard_output_by_default(capsys: pytest.CaptureFixture[str]) -> None:
    T = pk.transl(1, 2, 3)
    assert pk.trprint(T) is None
    assert capsys.readouterr().out == pk.trprint(T, file=None) + "\n"


def test_trprint_writes_to_file_with_label() -> None:
    buf = io.StringIO()
    T = np.stack([pk.transl(1, 2, 3), pk.trotx(0.5)])
    assert pk.trprint(T, label="T", file=buf) is None
    lines = buf.getvalue().splitlines()
    assert lines == ["T: " + line for line in pk.trprint(T, file=None).split("\n")]
    assert pk.trprint(T[0], label="A", file=None).startswith("A: t = (1, 2, 3); ")


def test_trprint_of_an_empty_batch_prints_nothing(capsys: pytest.CaptureFixture[str]) -> None:
    pk.trprint(np.zeros((0, 4, 4)))
    assert capsys.readouterr().out == ""


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"label": 3}, "label: expected a string"), ({"file": "out.txt"}, "file: expected a file")],
)
def test_trprint_bad_label_or_file(kwargs: dict[str, object], match: str) -> None:
    with pytest.raises(TypeError, match=match):
        pk.trprint(np.eye(4), **kwargs)  # type: ignore[call-overload]
