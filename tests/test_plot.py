"""posekit.plot: the drawn data of trplot and tranimate, labels, limits, files.

Matplotlib runs on the Agg backend. Figures are made with ``matplotlib.figure.Figure`` (not
pyplot) unless a test is about pyplot, so nothing needs closing. The 3D data of a
``Line3DCollection`` is read from ``_segments3d``, the array the collection projects when
drawn (matplotlib has no public getter for it).
"""

from __future__ import annotations

import io
import itertools
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib import animation
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from PIL import Image

import posekit as pk
from posekit.plot import MAX_LABELLED, FrameArtists, default_length, tranimate, trplot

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


def label_points(drawn: FrameArtists) -> np.ndarray:
    texts = (*drawn.axis_labels, *drawn.frame_labels)
    return np.array([t.get_position_3d() for t in texts]).reshape(-1, 3)


def shaft_lengths(drawn: FrameArtists) -> np.ndarray:
    seg = np.concatenate([segments(c) for c in drawn.axes])
    return np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1)


SCENES = {
    "one frame far away": pk.transl(100, 0, 0) @ pk.trotz(0.3),
    "the origin and a frame at 100": np.stack([np.eye(4), pk.transl(100, 0, 0)]),
    "a batch within 6": poses(20),
    "a batch within 2e4": pk.rand_tr(RNG, (5,), trange=(-1e4, 1e4)),
    "a batch within 2e-3": pk.rand_tr(RNG, (5,), trange=(-1e-3, 1e-3)),
    "a line of frames": np.stack([pk.transl(x, 0, 0) for x in (0.0, 3.0, 7.0)]),
    "far from the origin": pk.transl(1234567.5, 0, 0) @ pk.troty(1.0),
    "the gallery's frame": np.stack(
        [np.eye(4), pk.transl(1, 2, 0.5) @ pk.rpy2tr(20, 30, 40, unit="deg")]
    ),
}


def extent(T: np.ndarray) -> float:
    t = T.reshape(-1, 4, 4)[:, :3, 3]
    return float((t.max(axis=0) - t.min(axis=0)).max())


@pytest.mark.parametrize("name", SCENES)
def test_the_default_length_is_a_fifth_of_the_scene_and_at_least_1(name: str) -> None:
    T = SCENES[name]
    expected = max(1.0, extent(T) / 5.0)
    assert default_length(T) == expected
    drawn = trplot(T, ax=new_ax())
    np.testing.assert_allclose(shaft_lengths(drawn), expected, rtol=1e-9)


def test_arrow_length_scales_with_the_scene() -> None:
    T = np.stack([np.eye(4), pk.transl(3, -4, 12) @ pk.trotx(1.0)])  # 12 apart
    for scale in (1.0, 10.0, 1e3, 1e6):
        S = T.copy()
        S[:, :3, 3] *= scale
        drawn = trplot(S, ax=new_ax())
        np.testing.assert_allclose(shaft_lengths(drawn), max(1.0, 12.0 * scale / 5), rtol=1e-9)
    ax = new_ax()
    anim = tranimate(pk.transl(100, 0, 0), nframes=3, ax=ax, style="line")
    anim.save("unused.rec", writer=Recorder(ax.collections[0]))
    seg = segments(ax.collections[0])
    np.testing.assert_allclose(np.linalg.norm(seg[0, 1] - seg[0, 0]), 20.0)  # the path's extent
    assert default_length(pk.SE3(pk.transl(50, 0, 0))) == 1.0


@pytest.mark.parametrize("name", SCENES)
def test_limits_contain_every_frame_and_label_with_a_margin(name: str) -> None:
    drawn = trplot(SCENES[name], frame="A", ax=new_ax())
    lo, hi = limits(drawn.ax)
    pts = np.concatenate((drawn_points(drawn), label_points(drawn)))
    margin = 0.05 * float((pts.max(axis=0) - pts.min(axis=0)).max())
    assert np.all(pts.min(axis=0) - lo >= margin)
    assert np.all(hi - pts.max(axis=0) >= margin)


def tick_label_boxes(ax: object) -> list[tuple[str, object]]:
    """The window extents of the tick labels that are shown, drawn on an Agg canvas."""
    fig = ax.figure  # type: ignore[attr-defined]
    FigureCanvasAgg(fig)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    boxes = []
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):  # type: ignore[attr-defined]
        lo, hi = sorted(axis.get_view_interval())
        for tick in axis.get_major_ticks():
            label = tick.label1
            shown = label.get_visible() and label.get_text()
            if shown and lo - 1e-9 * (hi - lo) <= tick.get_loc() <= hi + 1e-9 * (hi - lo):
                boxes.append((label.get_text(), label.get_window_extent(renderer)))
    return boxes


@pytest.mark.parametrize("size", [(6.4, 4.8), (5.0, 5.0), (4.0, 4.0)])
@pytest.mark.parametrize("name", SCENES)
def test_tick_labels_do_not_overlap(name: str, size: tuple[float, float]) -> None:
    drawn = trplot(SCENES[name], ax=Figure(figsize=size).add_subplot(projection="3d"))
    boxes = tick_label_boxes(drawn.ax)
    assert len(boxes) >= 6  # at least two labelled ticks on each axis
    for (a, box_a), (b, box_b) in itertools.combinations(boxes, 2):
        assert not box_a.overlaps(box_b), (a, b)


def test_a_title_is_set_when_given() -> None:
    drawn = trplot(pk.transl(1, 0, 0), ax=new_ax(), title="transl(1, 0, 0)")
    assert drawn.ax.get_title() == "transl(1, 0, 0)"
    assert trplot(np.eye(4), ax=new_ax()).ax.get_title() == ""
    ax = new_ax()
    anim = tranimate(pk.trotx(1.0), nframes=2, ax=ax, title="rotx")
    anim.save("unused.rec", writer=Recorder(ax.collections[0]))
    assert ax.get_title() == "rotx"
    with pytest.raises(TypeError, match="title: expected a str, got 3"):
        trplot(np.eye(4), ax=new_ax(), title=3)  # type: ignore[arg-type]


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
    anim = tranimate(Ts, nframes=None, ax=ax, style="line", length=1.0)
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
    anim = tranimate(Ts, nframes=5, ax=ax, style="line", length=1.0)  # 5 frames, 2 segments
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
