"""fixed_layout (the trace figures' margins, measured from the texts): nothing drawn outside
the figure, legends beside or below the axes, never over them."""

from __future__ import annotations

import numpy as np

from npmdm_cli.report.figures.common import fixed_layout, plt


def _inside(bb, fig) -> bool:
    return (
        bb.x0 >= -1 and bb.y0 >= -1 and bb.x1 <= fig.bbox.width + 1 and bb.y1 <= fig.bbox.height + 1
    )


def _overlap(a, b) -> bool:
    i = a.intersection(a, b)
    return i is not None and i.width > 1 and i.height > 1


def test_long_labels_and_legends_stay_in_the_figure_and_off_the_axes(tmp_path):
    t = np.linspace(0, 300, 3000)
    fig, axes = plt.subplots(3, 1, figsize=(11, 8), sharex=True, squeeze=False)
    for k, ax in enumerate(axes[:, 0]):
        ax.plot(t, -123456.0 * 10.0**k * np.sin(t), label=f"a rather long legend entry {k}")
        ax.set_ylabel("a long y label (nm)")
        ax.set_title(f"panel {k}", loc="left")
        ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5))
    axes[-1, 0].set_xlabel("time t (s)")
    legend = fig.legend(["one", "two", "three"], loc="lower center", ncols=3)
    fig.suptitle("a two-line\nsuptitle")
    fixed_layout(fig, axes, legend)
    fig.savefig(tmp_path / "f.png")  # draws: the tick labels are the drawn ones
    r = fig.canvas.get_renderer()
    texts = [fig._suptitle]
    for ax in axes[:, 0]:
        texts += [ax._left_title, ax.yaxis.label, ax.xaxis.label, ax.yaxis.offsetText]
        for axis in (ax.xaxis, ax.yaxis):
            texts += [tk.label1 for tk in axis._update_ticks() if tk.label1.get_visible()]
    for text in texts:
        if text.get_text():
            assert _inside(text.get_window_extent(r), fig), text.get_text()
    legends = [legend] + [ax.get_legend() for ax in axes[:, 0]]
    for leg in legends:
        box = leg.get_window_extent(r)
        assert _inside(box, fig)
        assert not any(_overlap(box, ax.bbox) for ax in axes[:, 0])
    plt.close(fig)


def test_no_layout_engine_is_left(tmp_path):
    fig, axes = plt.subplots(1, 2, sharey=True, squeeze=False)
    fixed_layout(fig, axes)
    assert fig.get_layout_engine() is None
    assert axes[0, 0].get_position().x1 < axes[0, 1].get_position().x0
    plt.close(fig)
