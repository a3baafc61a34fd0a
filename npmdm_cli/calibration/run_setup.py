"""The set-up of ``npmdm run`` and ``npmdm.run()``: one sequence for the CLI and the API.

A run of a config applies, in this order, a machine model's settings (``--model``: its
overlay as ``--set`` items before the user's, so an explicit ``--set`` wins), a tuned
controller (``--controller-overlay``, before any ``--set``), then loads, validates and
expands the config (:func:`npmdm_cli.study.experiment.build_runs`); its results folder is
checked last (:meth:`RunSetup.results_folder`), after a dry run would have stopped. It lives
here, above the study, because the machine models are calibration's
(:mod:`.registry`, :func:`.output.overlay_sets`). An ensemble is the caller's: the CLI runs
its members, the API refuses it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from npmdm_cli.config.controller_overlay import (
    ControllerOverlay,
    apply_controller_overlay,
    experiment_sets,
    read_controller_overlay,
)
from npmdm_cli.config.overrides import INDEX, apply_override, parse_set_option
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.study.experiment import build_runs, check_model_folder, default_out_dir
from npmdm_cli.study.matrix import Run
from npmdm_cli.study.records import OutputDirError


@dataclass
class RunSetup:
    """A config ready to run: ``raw``, the validated ``base``, its ``runs`` and ``name``,
    the ``--set`` items applied, the model's overlay (``model_path``, ``model_overlay``)
    and manifest ``record`` (None without a model), and the tuned controller's name and
    the lines that say what it changed (None and [] without one)."""

    raw: dict
    base: ExperimentConfig
    runs: list[Run]
    name: str
    sets: list[str] | None
    record: dict[str, Any] | None = None
    model_path: Path | None = None
    model_overlay: Any = None
    tuned: str | None = None
    tuned_lines: list[str] = field(default_factory=list)

    def results_folder(self, out: str | Path | None) -> Path:
        """``out``, or the default ``results/<name>[@model][+tuned]``, checked: not an
        empty path, not a file, and no other model's results
        (:func:`~npmdm_cli.study.experiment.check_model_folder`).

        Raises :class:`~npmdm_cli.study.records.OutputDirError` (a usage error, exit 2) or
        :class:`~npmdm_cli.config.errors.ConfigError`.
        """
        if out is not None and str(out) == "":
            raise OutputDirError("--out: empty path (give a folder)")
        out_dir = (
            Path(out) if out is not None else default_out_dir(self.name, self.record, self.tuned)
        )
        if out_dir.exists() and not out_dir.is_dir():
            raise OutputDirError(f"--out {out_dir}: exists and is not a directory")
        check_model_folder(out_dir, "nominal" if self.record is None else self.record["name"])
        return out_dir


def prepare_run(
    path: Path,
    sets: list[str] | None,
    *,
    stem: str | None = None,
    model: str | None = None,
    controller_overlay: str | Path | None = None,
    loaded: tuple[dict, dict] | None = None,
) -> RunSetup:
    """The model's sets, the controller overlay and :func:`build_runs`, in that order.

    Parameters
    ----------
    path : pathlib.Path
        The config file (``<dict>`` with ``loaded`` for a mapping).
    sets : list of str or None
        The user's ``--set`` items.
    stem : str, optional
        The config's name for the model's ``only:`` keys (default ``path.stem``).
    model : str, optional
        A single machine model (a name or an overlay file), not an ensemble.
    controller_overlay : str or pathlib.Path, optional
        A tuned controller (the overlay ``npmdm tune`` writes).
    loaded : tuple, optional
        ``load_yaml(path)`` when the caller has it (a mapping's ``(raw, {})``).

    Raises
    ------
    ConfigError
        On an unknown model, a bad overlay or an invalid config.
    """
    stem = Path(path).stem if stem is None else stem
    record, n_model, model_path, model_ov = None, 0, None, None
    if model is not None:  # the overlay's settings first, so an explicit --set wins
        from npmdm_cli.calibration import registry  # pandas: only with a model
        from npmdm_cli.calibration.output import overlay_sets

        model_path, model_ov = registry.load(model, Path("configs"))
        model_sets = overlay_sets(model_path, stem)
        sets, n_model = model_sets + (sets or []), len(model_sets)
        record = registry.model_record(model_path, model_ov)
    tuned, tuned_lines = None, []
    if controller_overlay is not None:  # the tuned controller before any --set
        if loaded is None:
            loaded = load_yaml(path)
        ctrl_ov, sets, tuned_lines = tuned_experiment(
            loaded[0], sets, n_model, Path(controller_overlay)
        )
        tuned = ctrl_ov.name
    raw, base, runs, name = build_runs(path, sets, loaded=loaded)
    return RunSetup(raw, base, runs, name, sets, record, model_path, model_ov, tuned, tuned_lines)


def _picks_controllers(key: str) -> bool:
    """Whether ``--set KEY`` chooses the controllers (the list, or one whole entry)."""
    head, _, index = key.partition(".")
    return head == "controllers" and (not index or INDEX.fullmatch(index) is not None)


def tuned_experiment(
    raw: dict, sets: list[str] | None, n_model: int, source: Path
) -> tuple[ControllerOverlay, list[str] | None, list[str]]:
    """Apply the overlay file ``source`` to the experiment mapping ``raw`` (in place) as
    ``run --controller-overlay`` does.

    Parameters
    ----------
    raw : dict
        The experiment's raw mapping (``load_yaml``), changed in place.
    sets : list of str or None
        The ``--set`` items, the first ``n_model`` a machine model's.
    n_model : int
        How many of ``sets`` are the model's.
    source : pathlib.Path
        The overlay file.

    Returns
    -------
    tuple
        ``(overlay, --set items, lines)``. A user's ``--set controllers=[...]`` (the whole
        list) or ``--set controllers.N=...`` (one whole entry) is applied to ``raw`` first,
        in the order given, and leaves the items, so that the overlay tunes the entries
        chosen that run its preset; the overlay's experiment paths go after the model's
        items (``tune`` tuned on top of the model) and before the user's, which still win.

    Raises
    ------
    ConfigError
        An unreadable overlay, an experiment without the overlay's preset, a bad path.
    """
    ov = read_controller_overlay(source)
    sets = list(sets) if sets is not None else None
    if sets:
        keep = sets[:n_model]
        for item in sets[n_model:]:
            key, value = parse_set_option(item)
            if _picks_controllers(key):
                apply_override(raw, key, value)
            else:
                keep.append(item)
        sets = keep
    lines = apply_controller_overlay(raw, ov, source)
    if n_model:
        sets = [*sets[:n_model], *experiment_sets(ov), *sets[n_model:]]
    return ov, sets, lines


__all__ = ["RunSetup", "prepare_run", "tuned_experiment"]
