"""Reading a config file and validating it as a pydantic model, every problem one line.

The pieces live in their homes: :mod:`~npmdm_cli.config.yaml` (strict YAML, key lines, the
hostile-input limits of :mod:`~npmdm_cli.config.limits`), :mod:`~npmdm_cli.config.overrides`
(``--set``) and :mod:`~npmdm_cli.config.errors` (pydantic errors as ``WHERE: key: message``).
"""

from pathlib import Path
from typing import TypeVar

from pydantic import BaseModel, ValidationError

from npmdm_cli.config.errors import ConfigError, format_validation_error, valid_keys_from_model
from npmdm_cli.config.yaml import load_yaml

M = TypeVar("M", bound=BaseModel)


def load_validated(path: Path, model: type[M], what: str) -> tuple[M, dict, dict]:
    """Read the YAML file ``path`` and validate it as ``model``: ``(config, line map, raw)``.

    A missing file is ``"PATH: no such WHAT"``; every validation problem is one
    ``PATH:LINE: key: message`` line with "did you mean" among ``model``'s keys.
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError([f"{path}: no such {what}"])
    raw, lines = load_yaml(path)
    try:
        return model.model_validate(raw), lines, raw
    except ValidationError as exc:
        valid = valid_keys_from_model(model)
        raise ConfigError(format_validation_error(exc, str(path), lines, valid, data=raw)) from None
