"""Scene configuration: schema validation with one-line messages naming the field."""

from __future__ import annotations

from pathlib import Path

import jsonschema
import yaml


class ConfigError(ValueError):
    """Invalid configuration; the message names the field and the allowed values."""


def _where(err) -> str:
    path = ".".join(str(p) for p in err.absolute_path)
    return path or "<top level>"


def _message(err) -> str:
    v = err.validator
    where = _where(err)
    if v == "additionalProperties":
        extra = sorted(set(err.instance) - set(err.schema.get("properties", {})))
        allowed = ", ".join(sorted(err.schema.get("properties", {})))
        return f"{where}: unknown key(s) {', '.join(extra)} (allowed: {allowed})"
    if v == "required":
        return f"{where}: {err.message}"
    if v in ("exclusiveMinimum", "minimum", "exclusiveMaximum", "maximum"):
        op = {"exclusiveMinimum": ">", "minimum": ">=", "exclusiveMaximum": "<", "maximum": "<="}[v]
        return f"{where}: must be {op} {err.validator_value}, got {err.instance!r}"
    return f"{where}: {err.message}"


def validate_config(config: dict, schema_path) -> dict:
    """Validate ``config`` against the YAML JSON-schema; raise :class:`ConfigError`."""
    schema = yaml.safe_load(Path(schema_path).read_text())
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(config), key=lambda e: list(e.absolute_path))
    if errors:
        raise ConfigError(_message(errors[0]))
    for key in ("fig3", "fig6", "accuracy"):
        r = config[key]["mu_ratio"]
        if r["min"] >= r["max"]:
            raise ConfigError(f"{key}.mu_ratio: min ({r['min']}) must be < max ({r['max']})")
    k = config["fig5"]["kh"]
    if k["min"] >= k["max"]:
        raise ConfigError(f"fig5.kh: min ({k['min']}) must be < max ({k['max']})")
    return config
