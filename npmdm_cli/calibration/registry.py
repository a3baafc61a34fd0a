"""The machine models that ship with npmdm, and what applying one to a config changes.

A model is an overlay file (:class:`npmdm_cli.calibration.output.Overlay`), or an
*ensemble* (:class:`Ensemble`): a file naming two or more overlays (``members``) that are
all run, so that every predicted cell gets a low and a high value
(:mod:`npmdm_cli.thesis.bands`). The shipped ones live in this package's ``overlays/``
folder, so ``--model NAME`` works from any directory once npmdm is installed;
``configs/machine`` of the checkout points there. A path to a model file works as well.

For a config a model is applied to, :func:`change_lines` says which keys it sets, grouped by
part, with the value each replaces, and :func:`setup_warnings` names every way the
config's set-up differs from the one the model was fitted under (``fitted_under``).
"""

from __future__ import annotations

import difflib
import hashlib
from pathlib import Path
from typing import Any, Literal

from pydantic import Field, ValidationError

from npmdm_cli.calibration.output import SETUP_KEYS, Overlay, part_of, read_overlay
from npmdm_cli.calibration.plans import resolve_config
from npmdm_cli.config.errors import ConfigError, format_validation_error
from npmdm_cli.config.overrides import param_path, scoped_values
from npmdm_cli.config.schema import ExperimentConfig
from npmdm_cli.config.yaml import load_yaml
from npmdm_cli.models.parameters import Strict
from npmdm_cli.study.experiment import build_runs, load_config

#: Where the shipped models live (package data).
OVERLAYS_DIR = Path(__file__).resolve().with_name("overlays")
#: ``runs.csv``'s ``model`` value (and a manifest's) without ``--model``.
NOMINAL = "nominal"


def shipped() -> dict[str, Path]:
    """Name -> file of every model shipped with the package, by name."""
    return {p.stem: p for p in sorted(OVERLAYS_DIR.glob("*.yaml"))}


def _is_path(model: str) -> bool:
    return Path(model).suffix in (".yaml", ".yml") or "/" in model


def _unknown(what: str, model: str, have: dict[str, Path]) -> ConfigError:
    near = difflib.get_close_matches(model, list(have), n=1)
    hint = f"; did you mean {near[0]!r}?" if near else ""
    available = ", ".join(sorted(have)) or "none"
    return ConfigError([f"{what}: unknown model (available: {available}){hint}"])


def resolve(model: str, configs_dir: Path | None = None) -> Path:
    """The overlay file of ``--model MODEL``.

    A name is looked up among the shipped models, then in ``CONFIGS_DIR/machine/`` (a
    catalogue of one's own); anything with a ``.yaml`` suffix or a ``/`` is a file path.

    Raises
    ------
    ConfigError
        One line: no such file, or an unknown name with the available ones and the
        nearest ("did you mean").
    """
    if _is_path(model):
        p = Path(model)
        if p.is_file():
            return p
        raise ConfigError([f"--model {model}: no such overlay file"])
    have = shipped()
    if model in have:
        return have[model]
    if configs_dir is not None:
        cand = Path(configs_dir) / "machine" / f"{model}.yaml"
        if cand.is_file():
            return cand
        have.update({p.stem: p for p in (Path(configs_dir) / "machine").glob("*.yaml")})
    raise _unknown(f"--model {model}", model, have)


def load(model: str, configs_dir: Path | None = None) -> tuple[Path, Overlay]:
    """:func:`resolve` and :func:`read_overlay` (every problem is one ConfigError line)."""
    path = resolve(model, configs_dir)
    if is_ensemble(path):
        raise ConfigError([f"{path}: an ensemble, where a single overlay is needed"])
    return path, read_overlay(path)


class Ensemble(Strict):
    """Several overlays run side by side: each predicted cell gets the members' lowest,
    highest and central (geometric mean) value (:mod:`npmdm_cli.thesis.bands`).

    ``members`` are model names (as ``--model`` takes them) or overlay files, a relative
    path read from the ensemble file's folder; ``rule`` says how they were chosen.
    """

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    status: Literal["ensemble"]
    description: str = ""
    members: list[str] = Field(min_length=2)
    rule: str = Field(min_length=1)


def is_ensemble(path: Path) -> bool:
    """Whether the model file at ``path`` says ``status: ensemble`` (parsing errors are
    left to the reader that follows)."""
    try:
        raw, _ = load_yaml(path)
    except ConfigError:
        return False
    return isinstance(raw, dict) and raw.get("status") == "ensemble"


def read_ensemble(path: Path) -> Ensemble:
    """Load and validate an ensemble file; every problem is one ConfigError line naming the
    file and the key."""
    raw, lines = load_yaml(path)
    if not isinstance(raw, dict):
        raise ConfigError([f"{path}: an ensemble is a mapping (name, status, members, rule)"])
    try:
        return Ensemble.model_validate(raw)
    except ValidationError as exc:
        problems = format_validation_error(exc, str(path), lines, data=raw)
        raise ConfigError(["; ".join(problems)]) from None


def ensemble_members(
    path: Path, ens: Ensemble, configs_dir: Path | None = None
) -> list[tuple[str, Path, Overlay]]:
    """``(label, file, overlay)`` of each member; the label (the file's stem) names its
    results folder and its columns.

    Raises
    ------
    ConfigError
        One line naming the ensemble file and the member: no such file, an unknown name
        ("did you mean"), a member that is itself an ensemble, a member given twice, or two
        members with one label.
    """
    out: list[tuple[str, Path, Overlay]] = []
    where = f"{path}: members"
    for member in ens.members:
        if _is_path(member):
            file = Path(member) if Path(member).is_absolute() else Path(path).parent / member
            if not file.is_file():
                raise ConfigError([f"{where}: {member}: no such overlay file"])
        else:
            try:
                file = resolve(member, configs_dir)
            except ConfigError:
                have = shipped()
                if configs_dir is not None:
                    have.update({p.stem: p for p in (Path(configs_dir) / "machine").glob("*.yaml")})
                raise _unknown(f"{where}: {member}", member, have) from None
        if is_ensemble(file):
            raise ConfigError([f"{where}: {member} is an ensemble; members must be overlays"])
        label = file.stem
        if any(f.resolve() == file.resolve() for _, f, _ in out):
            raise ConfigError([f"{where}: {member} is given twice"])
        if any(lab == label for lab, _, _ in out):
            raise ConfigError(
                [f"{where}: two members named {label!r} (their results would share a folder)"]
            )
        out.append((label, file, read_overlay(file)))
    return out


def load_ensemble(
    model: str, configs_dir: Path | None = None
) -> tuple[Path, Ensemble, list[tuple[str, Path, Overlay]]] | None:
    """The ensemble file of ``--model MODEL``, its contents and its members; None when the
    model is a single overlay (an unknown model raises as :func:`resolve`)."""
    path = resolve(model, configs_dir)
    if not is_ensemble(path):
        return None
    ens = read_ensemble(path)
    return path, ens, ensemble_members(path, ens, configs_dir)


def ensemble_record(path: Path, ens: Ensemble, members: list[tuple[str, Path, Overlay]]) -> dict:
    """What ``bands.json`` keeps of an ensemble: name, file hash, rule, each member's record."""
    return {
        "name": ens.name,
        "status": ens.status,
        "path": str(path),
        "sha256": file_sha256(path),
        "rule": ens.rule,
        "members": {label: model_record(f, ov) for label, f, ov in members},
    }


def file_sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def model_record(path: Path, ov: Overlay) -> dict[str, Any]:
    """What manifest.json keeps of the model a run used: name, file hash, both parts."""
    return {
        "name": ov.name,
        "status": ov.status,
        "path": str(path),
        "sha256": file_sha256(path),
        "plant": dict(ov.plant),
        "implementation": dict(ov.implementation),
        "only": {k: list(v) for k, v in ov.only.items()},
    }


def _lookup(doc: Any, key: str) -> tuple[bool, Any]:
    """The value at a dotted path of a config dump (``(False, None)`` if absent)."""
    cur = doc
    for part in key.split("."):
        if isinstance(cur, dict) and part in cur:
            cur = cur[part]
        elif isinstance(cur, list | tuple) and part.isdigit() and int(part) < len(cur):
            cur = cur[int(part)]
        else:
            return False, None
    return True, cur


def applied(ov: Overlay, config: str | None) -> dict[str, Any]:
    """The values the model sets in experiment ``config`` (its file stem), by config path."""
    return scoped_values(ov.values, dict(ov.only), config)


def _short(v: Any) -> str:
    return f"{v:.6g}" if isinstance(v, float) else repr(v) if isinstance(v, str) else str(v)


def change_lines(
    ov: Overlay,
    config: str | None,
    before: dict | None = None,
    overridden: set[str] = frozenset(),
) -> list[str]:
    """One line per key the model sets in ``config``, grouped by part.

    ``before`` is the config's resolved dump without the model; where it holds the key,
    the line names the value replaced. A key in ``overridden`` (an explicit ``--set``,
    which wins over the model) is marked so.
    """
    values = applied(ov, config)
    lines = []
    for part, label in (("plant", "physics"), ("implementation", "controller, not physics")):
        keys = [k for k in values if part_of(k) == part]
        if not keys:
            continue
        lines.append(f"  {part} ({label}):")
        for k in keys:
            known, old = _lookup(before, k) if before is not None else (False, None)
            was = f" (replaces {_short(old)})" if known else ""
            if k in overridden:
                was += " (overridden by --set)"
            lines.append(f"    {k} = {_short(values[k])}{was}")
    return lines


def header_line(path: Path, ov: Overlay) -> str:
    return f"model {ov.name} ({ov.status}; {path}, sha256 {file_sha256(path)[:12]}):"


def setup_of(base: Any, raw: dict | None = None) -> dict[str, list[Any]]:
    """The :data:`SETUP_KEYS` values of a validated config (with any swept values)."""
    dump = base.model_dump(mode="json")
    sweep = (raw or {}).get("sweep") or {}
    out: dict[str, list[Any]] = {}
    for key in SETUP_KEYS:
        _, v = _lookup(dump, key)
        vals = [v]
        for section in ("product", "zip"):
            vals += list((sweep.get(section) or {}).get(key, []))
        out[key] = list(dict.fromkeys(vals))
    return out


def setup_warnings(
    ov: Overlay, config: str, setup: dict[str, list[Any]], name: str | None = None
) -> list[str]:
    """One line per :data:`SETUP_KEYS` value of a config that the model was not fitted
    under; the noise level only where the model does not set it itself."""
    sets = applied(ov, config)
    lines = []
    for key, fitted in ov.fitted_under.items():
        if key in sets or key not in setup:
            continue
        new = [v for v in setup[key] if v not in fitted]
        if new:
            lines.append(
                f"warning: {name or config}: {key} {', '.join(map(_short, new))}, but model "
                f"{ov.name} was fitted under {', '.join(map(_short, fitted))}"
            )
    return lines


def fitted_under(cfg: Any, source: Path) -> dict[str, list[Any]]:
    """The set-up of a calibration's training experiments (:data:`SETUP_KEYS` -> values),
    with its fixed values applied; a key fitted in an experiment is the model's own there."""
    out: dict[str, list[Any]] = {k: [] for k in SETUP_KEYS}
    fixed = [f"{k}={v!r}" for k, v in cfg.fixed.items()]
    for spec in cfg.experiments:
        fitted = {
            param_path(k)
            for k, p in cfg.parameters.items()
            if p.only is None or spec.config in p.only
        }
        raw, base, _, _ = build_runs(resolve_config(spec.config, Path(source).parent), fixed)
        for key, vals in setup_of(base, raw).items():
            if key not in fitted and key not in cfg.fixed:
                out[key] += [v for v in vals if v not in out[key]]
    return {k: v for k, v in out.items() if v}


def listing() -> list[str]:
    """``npmdm models``: one line per shipped model (status, scores, what it was fitted on)."""
    lines = []
    models = shipped()
    w = max([18, *(len(n) for n in models)])
    for name, path in models.items():
        try:
            if is_ensemble(path):
                ens = read_ensemble(path)
                lines.append(
                    f"{name:<{w}} {'ensemble':<17} members {', '.join(ens.members)}; "
                    f"rule: {ens.rule}"
                )
                continue
            ov = read_overlay(path)
        except ConfigError as exc:
            lines.append(f"{name:<{w}} unreadable: {exc.problems[0]}")
            continue
        fit = ov.fitted_on
        tables, ctrls = [], []
        for entry in fit.training:  # "config: Tables 4, 5 (pi_sfc, old_mrac_machine)"
            head, _, rest = entry.partition(" (")
            tables += [t for t in head.partition("Tables ")[2].split(", ") if t not in tables]
            ctrls += [c for c in rest.rstrip(")").split(", ") if c and c not in ctrls]
        on = f"Tables {', '.join(tables)} ({', '.join(ctrls)})" if tables else "nothing"
        source = Path(fit.calibration.split(" ")[0]).name or "-"
        lines.append(
            f"{name:<{w}} {ov.status:<17} {_scores(ov)}; fitted on {on}, {fit.protocol} "
            f"protocol, {source}"
        )
    return lines


def _scores(ov: Overlay) -> str:
    parts = []
    for split in ("train", "holdout"):
        s = ov.scores.get(split) or {}
        if s.get("n") and "median_factor" in s:
            parts.append(
                f"{split} median x{s['median_factor']:.2f}, "
                f"{s.get('within_x2', 0)}/{s['n']} cells within x2"
            )
        elif split == "holdout" and ov.scores.get("cross_validated"):
            cv = ov.scores["cross_validated"]
            a, b = cv.get("adaptive") or {}, cv.get("baseline") or {}
            parts.append(
                f"cross-validated on {','.join(cv.get('scored_folds', []))}: adaptive "
                + (f"x{a['median_factor']:.2f}" if "median_factor" in a else "-")
                + ", baseline "
                + (f"x{b['median_factor']:.2f}" if "median_factor" in b else "-")
            )
        else:
            parts.append(f"{split} not scored")
    return ", ".join(parts)


def resolved_dump(path: Path, sets: list[str] | None) -> dict | None:
    """The config at ``path`` with ``sets``, validated and dumped (None if it is invalid:
    the run itself then says why)."""
    try:
        raw, _, _ = load_config(path, sets)
        return ExperimentConfig.model_validate(raw).model_dump(mode="json")
    except (ConfigError, ValidationError):
        return None
