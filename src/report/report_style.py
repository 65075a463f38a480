"""One figure style for every report figure: journal column widths, 8 pt
text, fixed colours per lifter face, PNG at 300 dpi plus SVG."""

import os

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

import report_schema as schema  # noqa: E402

SINGLE_COLUMN_IN = 3.5
DOUBLE_COLUMN_IN = 7.0
PNG_DPI = 300

# Okabe-Ito colours (distinguishable with colour-vision deficiency).
FACE_COLOURS = {"FF": "#0072B2", "AL": "#009E73", "BF": "#D55E00", "TF": "#CC79A7"}
FACES = schema.PAPER_FACE_ORDER  # FF, AL, BF, TF
FACE_NAMES = {f: f"{schema.FACE_LONG_NAMES[f]} ({f})" for f in FACES}
SIGNAL_COLOUR = "#0072B2"  # a recorded signal (paper: blue)
AVERAGE_COLOUR = "#D62728"  # an average (paper: red)
RANDOM_COLOUR = "#E69F00"  # the random part (paper: yellow)
SPEED_CMAP = "viridis"  # particle / cell speed
SEQUENCE_CMAP = "plasma"  # ordered families of curves (fills, speeds)

STYLE = {
    "font.size": 8,
    "axes.titlesize": 8,
    "axes.labelsize": 8,
    "legend.fontsize": 7,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "axes.linewidth": 0.6,
    "lines.linewidth": 1.0,
    "lines.markersize": 3.5,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "xtick.top": True,
    "ytick.right": True,
    "legend.frameon": False,
    "axes.grid": True,
    "grid.linewidth": 0.3,
    "grid.alpha": 0.5,
    "savefig.dpi": PNG_DPI,
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.02,
    "svg.fonttype": "none",  # text stays text in the SVG
    "svg.hashsalt": "millsense",  # reproducible SVG ids
    "figure.constrained_layout.use": True,
}


def apply_style():
    plt.rcParams.update(STYLE)


def new_figure(width_in, height_in, nrows=1, ncols=1, **kw):
    fig, axes = plt.subplots(nrows, ncols, figsize=(width_in, height_in), squeeze=False, **kw)
    return fig, axes


def sequence_colours(n):
    """n colours along SEQUENCE_CMAP, avoiding its pale yellow end."""
    cmap = plt.get_cmap(SEQUENCE_CMAP)
    return [cmap(0.05 + 0.8 * k / max(n - 1, 1)) for k in range(n)]


def panel_label(ax, letter):
    """(a), (b), ... just outside the top-left corner of the axes, where no data can hide under it."""
    ax.annotate(f"({letter})", xy=(0, 1), xycoords="axes fraction", xytext=(-3, 3), textcoords="offset points",
                ha="right", va="bottom", fontweight="bold")


def save_figure(fig, out_dir, name):
    """Writes name.png (300 dpi) and name.svg; returns their file names."""
    png, svg = name + ".png", name + ".svg"
    fig.savefig(os.path.join(out_dir, png), dpi=PNG_DPI, metadata={"Software": None})
    fig.savefig(os.path.join(out_dir, svg), metadata={"Date": None, "Creator": None})
    plt.close(fig)
    return [png, svg]


def angle_axis(ax, label="angular position $\\theta$ (deg)"):
    ax.set_xlim(0, 360)
    ax.set_xticks(range(0, 361, 90))
    ax.set_xlabel(label)
