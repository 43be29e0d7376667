"""posekit.plot: the drawn data of trplot and tranimate, labels, limits, files.

Matplotlib runs on the Agg backend. Figures are made with ``matplotlib.figure.Figure`` (not
pyplot) unless a test is about pyplot, so nothing needs closing. The 3D data of a
``Line3DCollection`` is read from ``_segments3d``, the array the collection projects when
drawn (matplotlib has no public getter for it).
"""

from __future__ import annotations

import io
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib import animation
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from PIL import Image

import posekit as pk
from posekit.plot import MAX_LABELLED, FrameArtists, tranimate, trplot

RNG = np.random.default_rng(20240605)
EYE = np.eye(3)


def new_ax(size: float = 4.0) -> object:
    return Figure(figsize=(size, size)).add_subplot(projection="3d")


def segments(collection: object) -> np.ndarray:
    return np.asarray(collection._segments3d)  # type: ignore[attr-defined]


def poses(n: int) -> np.ndarray:
    return pk.rand_tr(RNG, (n,), trange=(-3.0, 3.0))


def pixels(path: Path | io.BytesIO) -> np.ndarray:
    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"), dtype=float)


# -- what is drawn --------------------------------------------------------------------------


@pytest.mark.parametrize("length", [1.0, 0.35, 2.5])
def test_axis_tips_are_T_applied_to_the_scaled_unit_axes(length: float) -> None:
    T = pk.transl(1, -2, 0.5) @ pk.rpy2tr(0.3, -0.7, 2.0)
    drawn = trplot(T, ax=new_ax(), length=length)
    tips = pk.homtrans(T, length * EYE)
    for i in range(3):
        seg = segments(drawn.axes[i])
        assert seg.shape == (1, 2, 3)
        np.testing.assert_allclose(seg[0, 0], T[:3, 3], atol=1e-14)
        np.testing.assert_allclose(seg[0, 1], tips[i], atol=1e-14)


def test_a_batch_is_one_collection_per_axis_in_C_order() -> None:
    Ts = poses(12).reshape(3, 4, 4, 4)
    drawn = trplot(Ts, ax=new_ax(), length=0.5)
    flat = Ts.reshape(-1, 4, 4)
    tips = pk.homtrans(flat[:, None], 0.5 * EYE)  # (12, 3 axes, 3)
    for i in range(3):
        seg = segments(drawn.axes[i])
        assert seg.shape == (12, 2, 3)
        np.testing.assert_allclose(seg[:, 0], flat[:, :3, 3], atol=1e-13)
        np.testing.assert_allclose(seg[:, 1], tips[:, i], atol=1e-13)
        assert segments(drawn.heads[i]).shape == (48, 2, 3)


def test_arrow_heads_start_at_the_tips_and_point_back_along_the_axis() -> None:
    T = pk.transl(0.2, 0.1, -1) @ pk.eul2tr(0.4, 1.1, -0.3)
    drawn = trplot(T, ax=new_ax(), length=2.0)
    tips = pk.homtrans(T, 2.0 * EYE)
    for i in range(3):
        head = segments(drawn.heads[i])
        np.testing.assert_allclose(head[:, 0], np.broadcast_to(tips[i], (4, 3)), atol=1e-14)
        back = pk.homtrans(pk.trinv(T), head[:, 1])  # head ends in frame coordinates
        along = back[:, i]
        assert np.all((along > 1.0) & (along < 2.0))
        across = np.delete(back, i, axis=1)
        assert np.all(np.linalg.norm(across, axis=1) > 0.0)


def test_rotations_are_drawn_at_the_origin_and_objects_with_A_are_accepted() -> None:
    R = pk.rotz(0.8) @ pk.rotx(0.2)

    class Pose:
        A = pk.r2t(R)

    for T in (R, Pose()):
        drawn = trplot(T, ax=new_ax())
        for i in range(3):
            np.testing.assert_allclose(segments(drawn.axes[i])[0], [np.zeros(3), R[:, i]])


def test_pose_objects_draw_through_trplot() -> None:
    T = pk.transl(1, 2, 3) @ pk.trotx(0.3)
    drawn = trplot(pk.SE3(T), ax=new_ax())
    np.testing.assert_allclose(segments(drawn.axes[1])[0], [T[:3, 3], T[:3, 3] + T[:3, 1]])
    q = pk.UnitQuaternion(pk.r2q(pk.roty(0.4)))
    by_method = q.plot(ax=new_ax(), frame="Q")
    np.testing.assert_allclose(segments(by_method.axes[0])[0], [np.zeros(3), pk.roty(0.4)[:, 0]])
    assert texts(by_method)[-1] == "$\\{Q\\}$"


def test_style_line_has_no_heads_and_rgb_colours_the_axes() -> None:
    T = pk.trotx(0.5)
    assert trplot(T, ax=new_ax(), style="line").heads == ()
    rgb = trplot(T, ax=new_ax(), style="rgb")
    for i, name in enumerate(("red", "green", "blue")):
        assert tuple(rgb.axes[i].get_colors()[0]) == to_rgba(name)
        assert tuple(rgb.heads[i].get_colors()[0]) == to_rgba(name)


def test_one_colour_or_one_per_axis() -> None:
    T = pk.troty(0.5)
    one = trplot(T, ax=new_ax(), color="magenta")
    assert all(tuple(c.get_colors()[0]) == to_rgba("magenta") for c in one.axes)
    three = trplot(T, ax=new_ax(), color=("k", (0.1, 0.2, 0.3), "#ff8800"))
    got = [tuple(c.get_colors()[0]) for c in three.axes]
    assert got == [to_rgba("k"), to_rgba((0.1, 0.2, 0.3)), to_rgba("#ff8800")]


# -- labels ---------------------------------------------------------------------------------


def texts(drawn: FrameArtists) -> list[str]:
    return [t.get_text() for t in (*drawn.axis_labels, *drawn.frame_labels)]


def test_a_named_frame_has_axis_and_origin_labels() -> None:
    T = pk.transl(1, 2, 3) @ pk.trotz(0.3)
    drawn = trplot(T, frame="A", ax=new_ax(), length=1.5)
    assert texts(drawn) == ["$X_{A}$", "$Y_{A}$", "$Z_{A}$", "$\\{A\\}$"]
    tips = pk.homtrans(T, 1.5 * EYE)
    for i, label in enumerate(drawn.axis_labels):
        out = np.array(label.get_position_3d()) - T[:3, 3]
        axis = tips[i] - T[:3, 3]
        np.testing.assert_allclose(np.cross(out, axis), 0.0, atol=1e-12)  # on the axis line
        assert np.dot(out, axis) > 1.5**2  # beyond the tip
        assert to_rgba(label.get_color()) == tuple(drawn.axes[i].get_colors()[0])


def test_labels_follow_frame_and_axislabels() -> None:
    T = pk.trotx(0.1)
    assert texts(trplot(T, ax=new_ax())) == ["X", "Y", "Z"]
    assert texts(trplot(T, ax=new_ax(), frame="B", axislabels=False)) == ["$\\{B\\}$"]
    assert texts(trplot(T, ax=new_ax(), axislabels=False)) == []


def test_batch_labels_are_numbered_names_or_given_names() -> None:
    Ts = poses(3)
    drawn = trplot(Ts, frame="F", ax=new_ax(), axislabels=False)
    assert texts(drawn) == ["$\\{F0\\}$", "$\\{F1\\}$", "$\\{F2\\}$"]
    named = trplot(Ts, frame=["w", "elbow", "tool"], ax=new_ax())
    assert texts(named)[:3] == ["$X_{w}$", "$Y_{w}$", "$Z_{w}$"]
    assert texts(named)[-3:] == ["$\\{w\\}$", "$\\{elbow\\}$", "$\\{tool\\}$"]


def test_large_batches_are_labelled_only_with_one_name_each() -> None:
    n = MAX_LABELLED + 1
    Ts = poses(n)
    assert texts(trplot(Ts, ax=new_ax())) == []
    assert texts(trplot(Ts, frame="A", ax=new_ax())) == []
    names = [f"f{k}" for k in range(n)]
    assert len(trplot(Ts, frame=names, ax=new_ax()).frame_labels) == n
    assert len(trplot(poses(MAX_LABELLED), ax=new_ax()).axis_labels) == 3 * MAX_LABELLED


def test_names_that_are_not_plain_are_shown_as_text_not_mathtext() -> None:
    drawn = trplot(pk.trotx(0.2), frame="a$^b", ax=new_ax())
    assert texts(drawn) == ["X_a$^b", "Y_a$^b", "Z_a$^b", "{a$^b}"]
    drawn.ax.figure.savefig(io.BytesIO(), format="png")  # mathtext would fail to parse


# -- limits and aspect ------------------------------------------------------------------------


def limits(ax: object) -> tuple[np.ndarray, np.ndarray]:
    lims = np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()])  # type: ignore[attr-defined]
    return lims[:, 0], lims[:, 1]


def drawn_points(drawn: FrameArtists) -> np.ndarray:
    return np.concatenate([segments(c).reshape(-1, 3) for c in (*drawn.axes, *drawn.heads)])


def test_limits_contain_every_origin_and_tip_with_equal_aspect() -> None:
    Ts = poses(30) @ pk.transl(0, 0, 5)
    drawn = trplot(Ts, ax=new_ax(), length=0.4)
    lo, hi = limits(drawn.ax)
    pts = drawn_points(drawn)
    assert np.all(pts >= lo)
    assert np.all(pts <= hi)
    spans = hi - lo
    box = np.asarray(drawn.ax._box_aspect)  # the box aspect set_box_aspect stores
    np.testing.assert_allclose(box / box.sum(), spans / spans.sum(), rtol=1e-12)


def test_an_existing_axes_keeps_its_artists_and_limits_grow() -> None:
    ax = new_ax()
    first = trplot(pk.transl(-4, 0, 0), ax=ax, frame="A")
    second = trplot(pk.transl(3, 2, 1), ax=ax, frame="B")
    assert first.ax is ax
    assert second.ax is ax
    assert all(c in ax.collections for c in (*first.axes, *second.axes))
    lo, hi = limits(ax)
    for drawn in (first, second):
        pts = drawn_points(drawn)
        assert np.all(pts >= lo)
        assert np.all(pts <= hi)
    again = limits(trplot(pk.transl(3, 2, 1), ax=ax).ax)  # nothing new: the limits stay
    np.testing.assert_allclose(again, (lo, hi))


def test_without_ax_a_pyplot_figure_is_made() -> None:
    drawn = trplot(pk.trotz(0.3))
    try:
        assert drawn.ax.figure is plt.gcf()
        assert drawn.ax.name == "3d"
        assert drawn.ax.get_xlabel() == "x"
    finally:
        plt.close(drawn.ax.figure)


def test_a_thousand_frames_draw_and_render() -> None:
    Ts = poses(1000)
    drawn = trplot(Ts, ax=new_ax(), length=0.2)
    assert [len(segments(c)) for c in drawn.axes] == [1000] * 3
    assert [len(segments(c)) for c in drawn.heads] == [4000] * 3
    assert texts(drawn) == []
    assert len(drawn.ax.collections) == 6
    drawn.ax.figure.savefig(io.BytesIO(), format="png", dpi=40)


# -- errors ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"T": np.eye(3)[:2]}, r"T: expected shape \(\.\.\., 4, 4\) or \(\.\.\., 3, 3\)"),
        ({"T": np.zeros((0, 4, 4))}, "T: expected at least one pose"),
        ({"T": np.full((4, 4), np.nan)}, "T: expected finite numbers"),
        ({"length": 0.0}, "length: expected a finite positive number"),
        ({"length": np.inf}, "length: expected a finite positive number"),
        ({"width": -1.0}, "width: expected a finite positive number"),
        ({"style": "dots"}, "style: expected one of 'arrow', 'line', 'rgb'"),
        ({"color": "notacolour"}, "color: expected a matplotlib colour"),
        ({"color": ("r", "g")}, "color: expected a matplotlib colour"),
        ({"style": "rgb", "color": "k"}, "color: style 'rgb' colours the axes"),
        ({"T": np.stack([np.eye(4)] * 2), "frame": ["a"]}, "frame: expected a name or"),
        ({"frame": 3}, "frame: expected a name or"),
    ],
)
def test_bad_arguments_raise_ValueError(kwargs: dict[str, object], match: str) -> None:
    args = {"T": np.eye(4), "ax": new_ax(), **kwargs}
    with pytest.raises(ValueError, match=match):
        trplot(**args)  # type: ignore[arg-type]


def test_bad_type_raises_TypeError() -> None:
    with pytest.raises(TypeError, match="T: expected real numbers"):
        trplot("identity", ax=new_ax())


# -- files ----------------------------------------------------------------------------------


def test_a_png_is_written_and_not_blank(tmp_path: Path) -> None:
    drawn = trplot(
        pk.transl(1, 2, 3) @ pk.rpy2tr(0.1, 0.2, 0.3), frame="A", style="rgb", ax=new_ax()
    )
    path = tmp_path / "frame.png"
    drawn.ax.figure.savefig(path, dpi=50)
    img = pixels(path)
    assert img.std() > 10.0
    red = (img[..., 0] > 200) & (img[..., 1] < 60) & (img[..., 2] < 60)
    assert red.sum() > 10  # the x axis is drawn in red


class Recorder(animation.AbstractMovieWriter):
    """A movie writer that keeps the x-axis shaft of every frame instead of pixels."""

    def __init__(self, collection: object) -> None:
        super().__init__(fps=1)
        self.collection = collection
        self.frames: list[np.ndarray] = []

    def setup(self, fig: object, outfile: object, dpi: object = None) -> None:
        super().setup(fig, outfile, dpi)

    def grab_frame(self, **savefig_kwargs: object) -> None:
        self.frames.append(segments(self.collection).copy())

    def finish(self) -> None:
        pass


def shafts_of(T: np.ndarray) -> np.ndarray:
    return np.stack((T[..., :3, 3], pk.homtrans(T, np.array([1.0, 0.0, 0.0]))), axis=-2)


def test_tranimate_moves_by_slerp_from_the_identity() -> None:
    T = pk.transl(1, 2, 0) @ pk.angvec2tr(2.0, [1, 1, 0])
    ax = new_ax()
    anim = tranimate(T, nframes=5, ax=ax, style="line")
    rec = Recorder(ax.collections[0])
    anim.save("unused.rec", writer=rec)
    expected = pk.trinterp(np.eye(4), T, np.linspace(0, 1, 5))
    np.testing.assert_allclose(np.array(rec.frames)[:, 0], shafts_of(expected), atol=1e-12)
    lo, hi = limits(ax)
    assert np.all(shafts_of(expected) >= lo)
    assert np.all(shafts_of(expected) <= hi)


def test_tranimate_along_a_batch_and_from_a_start() -> None:
    Ts = poses(3)
    ax = new_ax()
    anim = tranimate(Ts, nframes=None, ax=ax, style="line")
    rec = Recorder(ax.collections[0])
    anim.save("unused.rec", writer=rec)
    np.testing.assert_allclose(np.array(rec.frames)[:, 0], shafts_of(Ts), atol=1e-12)

    ax = new_ax()
    start = pk.trotz(-1.0)
    anim = tranimate(pk.trotz(1.0), start=start, nframes=3, ax=ax, style="line")
    rec = Recorder(ax.collections[0])
    anim.save("unused.rec", writer=rec)
    np.testing.assert_allclose(np.array(rec.frames)[1, 0], shafts_of(np.eye(4)), atol=1e-12)

    ax = new_ax()
    anim = tranimate(Ts, nframes=5, ax=ax, style="line")  # 5 frames over 2 segments
    rec = Recorder(ax.collections[0])
    anim.save("unused.rec", writer=rec)
    np.testing.assert_allclose(np.array(rec.frames)[::2, 0], shafts_of(Ts), atol=1e-12)
    mid = pk.trinterp(Ts[0], Ts[1], 0.5)
    np.testing.assert_allclose(rec.frames[1][0], shafts_of(mid), atol=1e-12)


def test_a_gif_is_written_with_every_frame_and_not_blank(tmp_path: Path) -> None:
    path = tmp_path / "move.gif"
    anim = tranimate(
        pk.transl(1, 1, 0) @ pk.trotz(1.5),
        nframes=4,
        fps=10,
        movie=path,
        ax=new_ax(2.5),
        frame="B",
        style="rgb",
        dpi=50,
    )
    assert isinstance(anim, animation.FuncAnimation)
    with Image.open(path) as im:
        assert im.n_frames == 4
        frames = []
        for k in range(im.n_frames):
            im.seek(k)
            frames.append(np.asarray(im.convert("RGB"), dtype=float))
    assert all(f.std() > 10.0 for f in frames)
    assert np.abs(frames[0] - frames[-1]).mean() > 0.5  # the frame moved


def test_mp4_without_ffmpeg_is_a_clear_error(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setattr(animation.writers, "is_available", lambda name: False)
    with pytest.raises(RuntimeError, match="needs ffmpeg"):
        tranimate(pk.trotx(1.0), nframes=2, movie=tmp_path / "m.mp4", ax=new_ax())
    assert not (tmp_path / "m.mp4").exists()


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"movie": "out.avi"}, ValueError, "movie: expected a file name ending in .gif or .mp4"),
        ({"movie": 3}, TypeError, "movie: expected a file name"),
        ({"nframes": 1}, ValueError, "nframes: expected an integer >= 2"),
        ({"nframes": 2.5}, ValueError, "nframes: expected an integer >= 2"),
        ({"fps": 0}, ValueError, "fps: expected an integer >= 1"),
        ({"start": np.stack([np.eye(4)] * 2)}, ValueError, "start: expected one pose"),
        ({"frame": ["a", "b"]}, ValueError, "frame: expected one name"),
    ],
)
def test_tranimate_bad_arguments(kwargs: dict[str, object], error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        tranimate(pk.trotx(1.0), ax=new_ax(), **kwargs)  # type: ignore[arg-type]


def test_the_animation_shows_inline_in_a_notebook() -> None:
    anim = tranimate(pk.trotx(1.0), nframes=2, ax=new_ax(1.5))
    assert matplotlib.rcParams["animation.html"] == "none"
    html = anim._repr_html_()
    assert "<script" in html
    assert "img" in html


def test_importing_the_plot_and_cli_modules_does_not_import_matplotlib() -> None:
    code = "import sys, posekit, posekit.plot, posekit.cli; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_trplot_and_tranimate_at_the_top_level() -> None:
    assert pk.trplot is trplot
    assert pk.tranimate is tranimate
