"""Reading a config: the public entry points of the config layer in one import.

In pipeline order: :mod:`npmdm_cli.config.yaml` (ruamel.yaml's parser with the strict
scalar rules, key lines, duplicate keys and the hostile-input limits),
:mod:`npmdm_cli.config.overrides` (``--set KEY=VALUE`` and the one dotted-path setter) and
:mod:`npmdm_cli.config.messages` (pydantic errors as ``WHERE: key: message`` lines); the
limits themselves are :mod:`npmdm_cli.config.limits`.
"""

from npmdm_cli.config.errors import ConfigError, format_path
from npmdm_cli.config.messages import format_validation_error, valid_keys_from_model
from npmdm_cli.config.overrides import apply_override, parse_scalar, parse_set_option, set_path
from npmdm_cli.config.yaml import load_yaml

__all__ = [
    "ConfigError",
    "apply_override",
    "format_path",
    "format_validation_error",
    "load_yaml",
    "parse_scalar",
    "parse_set_option",
    "set_path",
    "valid_keys_from_model",
]
