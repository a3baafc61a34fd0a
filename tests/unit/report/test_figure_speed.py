"""What makes the trace figures cheap keeps them as they were: the envelope, the layout run
once in :func:`npmdm_cli.report.figures.common.save`, figures as separate parallel jobs."""

from __future__ import annotations

import math

import numpy as np
from PIL import Image

from npmdm_cli.report import plots as P
from npmdm_cli.report.figures.common import DPI, envelope, plt, save


def test_envelope_keeps_min_and_max_of_every_bucket():
    rng = np.random.default_rng(1)
    n, bins = 123_457, 700
    t = np.arange(n) * 1e-4
    y = rng.standard_cauchy(n)  # heavy tails: spikes anywhere
    y[rng.integers(0, n, 50)] = np.nan
    tt, yy = envelope(t, y, bins=bins)
    k = math.ceil(n / bins)
    for b in range(math.ceil(n / k)):
        seg = y[b * k : (b + 1) * k]
        lo_hi = yy[2 * b : 2 * b + 2]
        assert np.nanmin(seg) == lo_hi.min() and np.nanmax(seg) == lo_hi.max()
        assert np.all((tt[2 * b : 2 * b + 2] >= t[b * k]) & (tt[2 * b : 2 * b + 2] <= t[-1]))
    assert np.all(np.diff(tt) >= 0)


def _pixels(path):
    return np.asarray(Image.open(path).convert("RGB"), dtype=int)


def _line_figure(t, y):
    fig, ax = plt.subplots(figsize=(6, 3), layout="constrained")
    ax.plot(t, y, lw=0.7)
    ax.set_xlabel("time t (s)")
    return fig, ax


def test_a_decimated_line_looks_like_the_full_one(tmp_path):
    """The envelope of 200 000 points draws (nearly) the pixels of all of them."""
    rng = np.random.default_rng(2)
    t = np.linspace(0.0, 10.0, 200_000)
    y = np.sin(2 * np.pi * 0.5 * t) + 0.05 * rng.normal(size=t.size)
    y[77_777] = 3.0  # one spike must stay visible
    full, ax = _line_figure(t, y)
    lim = ax.get_ylim()
    save(full, tmp_path / "full.png")
    dec, ax = _line_figure(*envelope(t, y))
    assert ax.get_ylim() == lim  # the same y extremes
    save(dec, tmp_path / "dec.png")
    a, b = _pixels(tmp_path / "full.png"), _pixels(tmp_path / "dec.png")
    assert a.shape == b.shape
    assert (np.abs(a - b).max(axis=2) > 96).mean() < 0.01


def test_save_gives_the_pixels_of_a_plain_savefig(tmp_path):
    """The layout run once by save() is the one savefig would do (outside legend, titles)."""

    def figure():
        fig, axes = plt.subplots(3, 2, figsize=(8, 6), sharex=True, layout="constrained")
        for i, ax in enumerate(axes.ravel()):
            ax.plot(np.arange(50), np.arange(50) ** (1 + i / 3), label=f"line {i}")
            ax.set_ylabel(f"quantity {i} (nm)")
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
        fig.legend(loc="outside lower center", ncols=3)
        fig.suptitle("a title\nand a second line")
        return fig

    save(figure(), tmp_path / "save.png")
    fig = figure()
    fig.savefig(tmp_path / "plain.png", dpi=DPI)
    plt.close(fig)
    assert np.array_equal(_pixels(tmp_path / "save.png"), _pixels(tmp_path / "plain.png"))


def _write(path, text):
    path.write_text(text)


def test_parts_of_a_task_run_as_separate_jobs(tmp_path):
    out = [tmp_path / f"{name}.txt" for name in "abc"]
    parts = [(_write, (p, p.stem), float(i)) for i, p in enumerate(out)]
    task = P.Task(out, {"k": 1}, lambda: None, (), tmp_path / "t.hash", parts=parts)
    assert P.run_tasks([task], jobs=2) == 1
    assert [p.read_text() for p in out] == ["a", "b", "c"]
    assert P.run_tasks([task], jobs=2) == 0  # the sidecar is written after every part


def test_save_draws_the_figure_once(tmp_path, monkeypatch):
    """No output-less layout draw inside savefig: the engine is run, then removed (None)."""
    from matplotlib.figure import Figure

    draws = []
    real = Figure.draw

    def counted(self, renderer):
        draws.append(renderer)
        return real(self, renderer)

    monkeypatch.setattr(Figure, "draw", counted)
    fig, axes = plt.subplots(2, 1, layout="constrained")
    axes[0].plot([0, 1], [1, 0])
    fig.legend(["a line"], loc="outside lower center")
    save(fig, tmp_path / "once.png")
    assert len(draws) == 1
    assert fig.get_layout_engine() is None
