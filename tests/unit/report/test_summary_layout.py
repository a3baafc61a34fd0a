"""errors.png and published.png, laid out by fixed_layout: every text inside the figure and
off the other axes, the legends (right of the axes, or below them when long) over no axes."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from matplotlib.legend import Legend

import npmdm_cli.report.figures.common as C
import npmdm_cli.report.plots as P

CONTROLLERS = ["pi_sfc", "old_mrac_machine", "new_mrac", "mrac_un", "dfmrac", "dfmrac_reduced"]


def _overlap(a, b) -> bool:
    i = a.intersection(a, b)
    return i is not None and i.width > 1 and i.height > 1


def _problems(fig) -> list[str]:
    """What a reader would see wrong in the drawn ``fig`` (empty: nothing)."""
    r = fig.canvas.get_renderer()
    inside = fig.bbox.padded(1)
    texts = [(None, t) for t in fig.texts]
    for ax in fig.axes:
        texts += [(ax, t) for t in (ax.title, ax._left_title, ax._right_title)]
        for axis in (ax.xaxis, ax.yaxis):
            texts += [(ax, axis.label), (ax, axis.offsetText)]
            texts += [(ax, tk.label1) for tk in axis._update_ticks() if tk.label1.get_visible()]
    boxes, out = [], []
    for owner, t in texts:
        if not (t.get_visible() and t.get_text().strip()):
            continue
        bb = t.get_window_extent(r)
        if not (inside.contains(bb.x0, bb.y0) and inside.contains(bb.x1, bb.y1)):
            out.append(f"outside the figure: {t.get_text()!r}")
        out += [f"over other axes: {t.get_text()!r}" for ax in fig.axes
                if ax is not owner and _overlap(bb, ax.bbox)]  # fmt: skip
        out += [f"{t.get_text()!r} over {u.get_text()!r}" for o, u, b in boxes
                if (o is not owner or o is None) and _overlap(bb, b)]  # fmt: skip
        boxes.append((owner, t, bb))
    for leg in fig.findobj(Legend):
        bb = leg.get_window_extent(r)
        if not (inside.contains(bb.x0, bb.y0) and inside.contains(bb.x1, bb.y1)):
            out.append("legend outside the figure")
        out += ["legend over an axes" for ax in fig.axes if _overlap(bb, ax.bbox)]
    return out


@pytest.fixture
def checked(monkeypatch):
    """The problems of every figure written through figures.common.save, in order."""
    found: list[list[str]] = []
    save_png = C.save_png

    def check(fig, path, **kw):
        out = save_png(fig, path, **kw)  # draws: the tick labels are the drawn ones
        assert fig.get_layout_engine() is None
        found.append(_problems(fig))
        return out

    monkeypatch.setattr(C, "save_png", check)
    return found


def _tables(index: pd.Index, controllers: list[str]) -> dict[str, pd.DataFrame]:
    rng = np.random.default_rng(0)
    base = 10.0 ** rng.uniform(-1, 3, size=(len(index), len(controllers)))
    return {
        "max_error_nm": pd.DataFrame(base * 4.0, index=index, columns=controllers),
        "rmse_nm": pd.DataFrame(base, index=index, columns=controllers),
    }


def test_a_sweep_with_a_legend_at_the_right(tmp_path, checked):
    index = pd.Index([5e-8, 1e-6, 1e-4, 5e-3], name="reference.amplitude_m")
    P.errors_plot(
        _tables(index, CONTROLLERS), ["reference.amplitude_m"], "sweep", tmp_path / "e.png"
    )
    assert checked == [[]]


def test_a_two_key_sweep_with_a_long_legend_below(tmp_path, checked):
    index = pd.MultiIndex.from_product(
        [[0.25, 0.5, 1.0, 2.0], [1e-7, 1e-3]],
        names=["reference.frequency_hz", "reference.amplitude_m"],
    )
    keys = list(index.names)
    P.errors_plot(_tables(index, CONTROLLERS), keys, "two keys", tmp_path / "e.png")
    assert checked == [[]]


def test_bars_with_long_rotated_controller_names(tmp_path, checked):
    index = pd.Index([0], name="run")
    names = ["a_rather_long_controller_name", "new_mrac_reduced", "dfmrac"]
    P.errors_plot(_tables(index, names), [], "bars", tmp_path / "e.png")
    assert checked == [[]]


def _comparison(rows: list, row_value) -> pd.DataFrame:
    out = []
    for k, row in enumerate(rows):
        for j, ctrl in enumerate(CONTROLLERS[:4]):
            for metric, scale in (("max_error_nm", 4.0), ("rmse_nm", 1.0)):
                out.append(
                    dict(
                        table=4,
                        row=row,
                        controller=ctrl,
                        metric=metric,
                        published=scale * (j + 1) * 10.0**k,
                        simulated=scale * (j + 1.5) * 10.0**k,
                        row_value=row_value(row),
                    )
                )
    return pd.DataFrame(out)


@pytest.mark.parametrize("kind", ["lines", "bars"])
def test_published_against_simulated(tmp_path, checked, kind, monkeypatch):
    if kind == "lines":
        frame = _comparison([5e-8, 1e-6, 1e-4, 5e-3], lambda r: r)
    else:
        frame = _comparison(["old MRAC"], lambda r: np.nan)
        frame["controller"] = frame["controller"] + "_with_a_long_name"
    seen, save = [], C.save

    strips = []

    def titled(fig, path):
        seen.append(fig._suptitle.get_text())
        strips.extend(ax.get_title() for ax in fig.axes if ax.get_ylabel() == "simulated / thesis")
        return save(fig, path)

    monkeypatch.setattr(C, "save", titled)
    P.comparison_plot(frame, {4: "reference.amplitude_m"}, tmp_path / "p.png", "an experiment")
    assert checked == [[]]
    # the title says how each is drawn: only the lines have hollow, dashed thesis markers
    how = "(filled, solid) vs thesis Table 4 (hollow, dashed)"
    if kind == "bars":
        how = "(blue) vs thesis Table 4 (grey)"
    assert seen == [f"an experiment: simulated {how}"]
    # the ratio strips: every cell is x1.5 or x(j + 1.5)/(j + 1) <= 1.5 from the thesis
    cells = 16 if kind == "lines" else 4
    assert strips == [f"{cells} of {cells} cells within x1.5"] * 2


def test_a_figure_legend_elsewhere_is_refused():
    fig, axes = C.plt.subplots(1, 2, squeeze=False)
    axes[0, 0].plot([0, 1], label="a")
    legend = fig.legend(loc="upper left")
    with pytest.raises(ValueError, match="not supported"):
        C.fixed_layout(fig, axes, legend)
    C.plt.close(fig)


@pytest.mark.parametrize("kind", ["lines", "bars"])
def test_nominal_and_calibrated_overlay(tmp_path, checked, kind):
    # reproduce --model's figure (report.model_pages): published, nominal and a model
    from npmdm_cli.report.model_pages import overlay_plot

    if kind == "lines":
        frame = _comparison([5e-8, 1e-6, 1e-4, 5e-3], lambda r: r)
    else:
        frame = _comparison(["old MRAC"], lambda r: np.nan)
    wide = frame.rename(columns={"simulated": "simulated_nominal"})
    wide["simulated_npmdm_fit4"] = wide["simulated_nominal"] * 3.0
    key = "reference.amplitude_m" if kind == "lines" else ""
    overlay_plot(wide, ["nominal", "npmdm_fit4"], key, tmp_path / "o.png", "an experiment")
    assert checked == [[]]
    assert (tmp_path / "o.png").stat().st_size
