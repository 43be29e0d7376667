"""Write the pictures of docs/gallery/ from the gallery scripts in docs/examples/.

The README shows these files; the site shows the same figures, rendered by sphinx-gallery
from the same scripts. Regenerate them with the ``plot`` extra installed::

    python docs/make_gallery.py            # into docs/gallery/
    python docs/make_gallery.py --out DIR  # elsewhere (CI checks that every script runs)

Each script runs as ``__main__`` with matplotlib's Agg backend; its first figure is saved
as the PNG named in ``PICTURES``, and a ``FuncAnimation`` it leaves in the variable
``anim`` is saved as the GIF named in ``ANIMATIONS``.
"""

from __future__ import annotations

import argparse
import runpy
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt

HERE = Path(__file__).resolve().parent
EXAMPLES = HERE / "examples"
DPI = 80

#: script in docs/examples -> picture in docs/gallery (its first figure).
PICTURES = {
    "plot_frame.py": "frame.png",
    "plot_chain.py": "chain.png",
    "plot_gimbal_lock.py": "gimbal_lock.png",
    "plot_slerp.py": "slerp.png",
    "plot_trajectory.py": "trajectory.png",
    "plot_average.py": "average.png",
}
#: script -> animation (the script's variable ``anim``).
ANIMATIONS = {"plot_slerp.py": "animation.gif"}


def make(script: str, out: Path) -> list[Path]:
    """Run one script and save its pictures into ``out``; return the files written."""
    plt.close("all")
    namespace = runpy.run_path(str(EXAMPLES / script), run_name="__main__")
    written = []
    if script in PICTURES:
        path = out / PICTURES[script]
        plt.figure(plt.get_fignums()[0]).savefig(path, dpi=DPI)
        written.append(path)
    if script in ANIMATIONS:
        path = out / ANIMATIONS[script]
        namespace["anim"].save(path, writer="pillow", dpi=DPI)
        written.append(path)
    plt.close("all")
    return written


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=HERE / "gallery", help="output folder")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    for script in sorted(set(PICTURES) | set(ANIMATIONS)):
        for path in make(script, args.out):
            print(f"{script} -> {path}")


if __name__ == "__main__":
    main()
