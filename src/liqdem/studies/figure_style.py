"""The book's figure style and the check that every figure it shows labels its axes (re-exported by
:mod:`.figures`, where the chapters reach them)."""

from __future__ import annotations

FIGSIZE = (7, 4)
"""The size of a one-panel figure (inches)."""


def check_labels(fig) -> None:
    """Raise ValueError unless every visible axes of ``fig`` that shows data has an x and a y label, its
    own or that of an axes it shares the axis with (a column of panels labelled once at the bottom): a
    figure a reader cannot read fails the book's build."""
    def labelled(ax, which):
        get = (lambda a: a.get_xlabel()) if which == "x" else (lambda a: a.get_ylabel())
        shared = (ax.get_shared_x_axes() if which == "x" else ax.get_shared_y_axes()).get_siblings(ax)
        return any(get(a).strip() for a in shared)
    for ax in fig.get_axes():
        if not ax.get_visible() or not ax.has_data() or ax.name != "rectilinear" or ax.get_label() == "<colorbar>":
            continue
        if not (labelled(ax, "x") and labelled(ax, "y")):
            raise ValueError(f"a figure's axes {ax.get_title()!r} lacks an axis label "
                             f"(x: {ax.get_xlabel()!r}, y: {ax.get_ylabel()!r})")


_CHECKED = []


def _check_figures_when_drawn():
    """Run :func:`check_labels` on every figure the book shows (once per process): in ``plt.show``, so that
    the cell fails, and when a figure is printed (a figure shown at the end of a cell: the error then
    stands in the page, which the checks of the built book refuse)."""
    if _CHECKED:
        return
    import matplotlib.pyplot as plt
    from matplotlib.backend_bases import FigureCanvasBase
    plain_print, plain_show = FigureCanvasBase.print_figure, plt.show

    def checked_print(self, *args, **kwargs):
        check_labels(self.figure)
        return plain_print(self, *args, **kwargs)

    def checked_show(*args, **kwargs):
        for num in plt.get_fignums():
            check_labels(plt.figure(num))
        return plain_show(*args, **kwargs)
    FigureCanvasBase.print_figure = checked_print
    plt.show = checked_show
    _CHECKED.append(True)


def style():
    """Matplotlib defaults readable at book width; figures at twice the pixel density (sharp on a
    high-resolution screen); every figure drawn must label its axes (:func:`check_labels`)."""
    import matplotlib as mpl
    try:  # in a notebook kernel, draw inline even when MPLBACKEND=Agg is exported (make book does)
        from IPython import get_ipython
        ip = get_ipython()
        if ip is not None and getattr(ip, "kernel", None) is not None:
            ip.run_line_magic("matplotlib", "inline")
            ip.run_line_magic("config", "InlineBackend.figure_formats = ['retina']")
    except ImportError:
        pass
    _check_figures_when_drawn()
    mpl.rcParams.update({"figure.figsize": FIGSIZE, "font.size": 12, "axes.labelsize": 12,
                         "axes.titlesize": 12, "legend.fontsize": 10, "xtick.labelsize": 11, "ytick.labelsize": 11,
                         "axes.grid": True, "grid.alpha": 0.3, "figure.dpi": 100, "savefig.dpi": 120,
                         "figure.constrained_layout.use": True})
