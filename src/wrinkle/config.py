"""Scene configuration: schema validation with one-line messages naming the field."""

from __future__ import annotations

import functools
import math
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
    if v == "type" and err.validator_value in ("integer", "number"):
        kind = "an integer" if err.validator_value == "integer" else "a number"
        return f"{where}: must be {kind}, got {err.instance!r}"
    if v in ("exclusiveMinimum", "minimum", "exclusiveMaximum", "maximum"):
        op = {"exclusiveMinimum": ">", "minimum": ">=", "exclusiveMaximum": "<", "maximum": "<="}[v]
        return f"{where}: must be {op} {err.validator_value}, got {err.instance!r}"
    return f"{where}: {err.message}"


def _non_finite(x, where=""):
    """The first field (dotted path) holding NaN or an infinity, or None. JSON-schema bounds
    let NaN through (every comparison with it is false) and an infinity past a lone minimum."""
    if isinstance(x, float) and not math.isfinite(x):
        return where or "<top level>", x
    items = x.items() if isinstance(x, dict) else enumerate(x) if isinstance(x, list) else ()
    for k, v in items:
        found = _non_finite(v, f"{where}.{k}" if where else str(k))
        if found:
            return found
    return None


def load_schema(schema_path) -> dict:
    """The YAML JSON-schema with its number ``$defs`` generated from
    :data:`wrinkle.options.QUANTITIES` (one declaration for the CLI and the config)."""
    from wrinkle.options import schema_defs

    schema = yaml.safe_load(Path(schema_path).read_text())
    schema.setdefault("$defs", {}).update(schema_defs())
    return schema


@functools.lru_cache(maxsize=4)
def _validator(schema_path):
    return jsonschema.Draft202012Validator(load_schema(schema_path))


def validate_config(config: dict, schema_path) -> dict:
    """Validate ``config`` against the YAML JSON-schema; raise :class:`ConfigError`."""
    found = _non_finite(config)
    if found:
        raise ConfigError(f"{found[0]}: must be a finite number, got {found[1]!r}")
    validator = _validator(str(schema_path))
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
