"""Learning curves from `lifelong_probe.py --json` records: one panel per world, brains overlaid.

Usage: python experiments/lifelong_figure.py OUT.png FILE.jsonl [FILE.jsonl ...]
           [--labels V5,default,random] [--title TEXT]
Per world (one file each, titled by its scenario), collisions per 1000 iterations in each tenth:
for every labelled brain the median over seeds (line) with the interquartile band; the random
walk dashed grey. A second row gives captures per 1000 the same way. The figure of the lifelong
study's characterisation (docs/notebook/lifelong-learning.md) is drawn by this script.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from colornav.plotting.runs import save_figure
from colornav.scenario import load_scenario

sys.path.insert(0, str(Path(__file__).resolve().parent))
from lifelong_targets import records  # noqa: E402  (one reader of the probe's records)

STYLE = {  # label -> (colour, line style); unknown labels cycle through COLOURS
    "random": ((0.45, 0.45, 0.45), "--"),
    "default": ((0.80, 0.25, 0.20), "-"),
}
COLOURS = [(0.15, 0.40, 0.75), (0.20, 0.60, 0.30), (0.55, 0.30, 0.65), (0.85, 0.55, 0.10)]


def style(label: str, i: int) -> tuple[tuple[float, float, float], str]:
    return STYLE.get(label, (COLOURS[i % len(COLOURS)], "-"))


def draw(out: Path, files: list[Path], labels: list[str], title: str) -> Path:
    fig = Figure(figsize=(4.2 * len(files), 5.4), layout="constrained")
    axes = np.atleast_2d(fig.subplots(2, len(files), squeeze=False))
    for col, f in enumerate(files):
        recs = records(f)
        for key, ax in (("collisions", axes[0, col]), ("captures", axes[1, col])):
            for i, label in enumerate(lb for lb in labels if lb in recs):
                rec = recs[label]
                v = np.asarray([r[key] for r in rec["rows"]], dtype=float)
                x = (np.arange(v.shape[1]) + 1) * rec["tenth"] / 1000.0
                q = np.percentile(v, [25, 50, 75], axis=0)
                colour, ls = style(label, i)
                if label != "random":
                    ax.fill_between(x, q[0], q[2], color=colour, alpha=0.2, lw=0)
                ax.plot(x, q[1], color=colour, ls=ls, marker="o", ms=3, label=label)
            ax.grid(alpha=0.3)
            ax.set_ylabel(f"{key} / 1000 it.", fontsize=8)
        seeds = next(iter(recs.values()))["seeds"]
        scenario = next(iter(recs.values()))["scenario"]
        name = f"{load_scenario(scenario).name} ({Path(scenario).name})"
        axes[0, col].set_title(
            f"{name}, seeds {min(seeds)}-{max(seeds)} (n = {len(seeds)})", fontsize=9
        )
        axes[1, col].set_xlabel("iterations (thousands, end of each tenth)", fontsize=8)
    axes[0, 0].legend(fontsize=7, frameon=False)
    fig.suptitle(title + " (median over seeds, interquartile band)", fontsize=10)
    return save_figure(fig, out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("files", type=Path, nargs="+")
    ap.add_argument("--labels", default="V5,default,random")
    ap.add_argument("--title", default="Lifelong learning, learning on throughout")
    a = ap.parse_args()
    print(draw(a.out, a.files, a.labels.split(","), a.title))


if __name__ == "__main__":
    main()
