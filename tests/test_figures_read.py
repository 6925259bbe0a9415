"""The figures a liquefaction researcher reads: the q–ε_a loops zoomed in panel by panel
(liqdem.studies.cyclic.loop_panels), the paper's void ratios beside ours in the legends, and that the
redrawn figures label their axes."""

import matplotlib
import numpy as np
import pytest
import xarray as xr

from liqdem.presets import TARGET_VOID_RATIO
from liqdem.studies import cyclic, figures

matplotlib.use("Agg")


def _cyclic(da, nl, per_cycle=20):
    """A hand-made cyclic history: cycle k a loop of double amplitude da[k-1] (strain), q between ±60 kPa."""
    n = len(da)
    cycle = np.repeat(np.arange(1, n + 1), per_cycle)
    phase = np.tile(np.linspace(0, 2 * np.pi, per_cycle, endpoint=False), n)
    amp = np.repeat(np.asarray(da, float) / 2, per_cycle)
    return xr.Dataset(
        {"q": ("record", 60e3 * np.sin(phase)), "cycle": ("record", cycle),
         "axial_strain": ("record", amp * np.sin(phase - 0.3)),
         "cycle_number": ("cycle_index", np.arange(1, n + 1)), "double_amplitude_strain": ("cycle_index", np.asarray(da, float))},
        attrs={"initial_liquefaction_cycle": nl, "q_amplitude": 60e3, "void_ratio_before_shear": 0.75})


def test_loop_panels_zoom_in_on_the_cycles_before_liquefaction():
    da = [0.002, 0.0022, 0.003, 0.0045, 0.02, 0.08]
    panels = cyclic.loop_panels(_cyclic(da, nl=5))
    assert [ks for _, ks in panels] == [[1, 2, 3, 4, 5, 6], [1, 2, 3, 4], [1, 2, 3]]
    assert panels[1][0] == "before initial liquefaction: cycles 1–4" and panels[2][0] == "narrow loops: cycles 1–3"
    # no liquefaction and every loop narrow: one panel, not three copies of it
    assert [ks for _, ks in cyclic.loop_panels(_cyclic([0.002] * 3, nl=-1))] == [[1, 2, 3]]
    # liquefaction in cycle 1: nothing before it to zoom in on
    assert [t for t, _ in cyclic.loop_panels(_cyclic([0.05, 0.08], nl=1))] == ["all cycles"]


@pytest.fixture
def close_figures():
    import matplotlib.pyplot as plt
    yield
    plt.close("all")


def test_the_loops_get_a_labelled_panel_each(close_figures):
    fig = figures.fig_loops(_cyclic([0.002, 0.0022, 0.003, 0.0045, 0.02, 0.08], nl=5))
    figures.check_labels(fig)
    panels = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]
    assert len(panels) == 3 and all(ax.get_xlabel() == "axial strain ε_a (%)" for ax in panels)
    widths = [np.ptp(ax.get_xlim()) for ax in panels]
    assert widths[0] > widths[1] > widths[2], "each panel zooms in on the strains of the one before"


def test_the_legend_gives_the_paper_s_void_ratio():
    ds = xr.Dataset(attrs={"void_ratio_before_shear": 0.7512})
    assert figures.label("UC2", ds) == "UC2 (medium), e = 0.751"
    assert figures.label("UC2", ds, paper=True) == f"UC2 (medium), e = 0.751 (paper {TARGET_VOID_RATIO['UC2']:.3f})"
    assert figures.paper_void_ratio("UC1-cyclic") == TARGET_VOID_RATIO["UC1"]


def test_the_paper_s_figures_from_this_build_are_labelled(close_figures):
    d = figures.repo_root() / "data" / "quick"
    if not all((d / f"{t}.nc").exists() for t in figures.TESTS):
        pytest.skip("no quick-scale data in data/quick (make data)")
    hist = figures.load_histories(d)
    for fig in (figures.fig3(hist), figures.fig5(hist["UC1-cyclic"]), figures.fig7(hist)):
        figures.check_labels(fig)
        texts = [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]
        assert any(f"(paper {TARGET_VOID_RATIO['UC1']:.3f})" in t for t in texts), texts
    a = figures.fig7(hist).axes[0]
    assert all(t.get_text() and "10^" not in t.get_text() for t in a.get_xticklabels() if a.get_xlim()[0] <= t.get_position()[0] <= a.get_xlim()[1])


def test_every_paper_line_of_the_calibration_is_labelled(close_figures):
    from liqdem import presets
    from liqdem.studies import ensemble_plots
    rec = presets.CALIBRATIONS.get((presets.DEFAULT_BOUNDARY, presets.ROLLING_LEVER_ARM))
    fig = ensemble_plots.calibration(rec, presets.DEFAULT_BOUNDARY, presets.ROLLING_LEVER_ARM)
    figures.check_labels(fig)
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert texts == [f"{s}: the paper's e = {TARGET_VOID_RATIO[s]:.3f}" for s in ("UC1", "UC2", "UC3")]
