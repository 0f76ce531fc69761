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
    _check_grid(config["path"].get("grid"), config["nu"])
    return config


def _check_grid(grid, nu):
    """The 3-D diagram's grid explores below every ratio's Biot threshold (above it the flat
    state fails by the Biot mode, the analytic crease of Fig 8, which no exploration follows)."""
    if not grid or not grid["growth_ratios"]:
        return
    from wrinkle.analytic.critical import biot_threshold

    top = max(grid["growth_ratios"])
    for m in grid["mu_ratios"]:
        kink = biot_threshold(m, nu)
        if kink is not None and top >= kink:
            raise ConfigError(
                f"path.grid.growth_ratios: {top:g} is not below the Biot threshold {kink:.4g} "
                f"of mu_ratio {m:g} (the explorations hold below it)"
            )


def _type_text(node, defs):
    """Type and range of a schema node (a ``$ref`` to a declared quantity gives its range)."""
    if "$ref" in node:
        name = node["$ref"].rsplit("/", 1)[-1]
        from wrinkle.options import QUANTITIES

        if name in QUANTITIES:
            q = QUANTITIES[name]
            return f"{q.kind} in {q.range_text()}"
        return _type_text(defs[name], defs)
    if "oneOf" in node:
        return " or ".join(_type_text(n, defs) for n in node["oneOf"])
    if "enum" in node:
        return "one of " + ", ".join(f"`{v}`" for v in node["enum"])
    t = node.get("type", "")
    if t == "array":
        items = node.get("items", {})
        ref = items.get("$ref", "").rsplit("/", 1)[-1]
        if items.get("type") == "object" or defs.get(ref, {}).get("type") == "object":
            return "list (entries below)"
        return f"list of {_type_text(items, defs)}"
    bounds = []
    for key, op in (
        ("minimum", ">="),
        ("exclusiveMinimum", ">"),
        ("maximum", "<="),
        ("exclusiveMaximum", "<"),
    ):
        if key in node:
            bounds.append(f"{op} {node[key]}")
    return t + (f" ({', '.join(bounds)})" if bounds else "")


def _describe(node, defs, path, out):
    if "$ref" in node and node["$ref"].rsplit("/", 1)[-1] in defs:
        target = defs[node["$ref"].rsplit("/", 1)[-1]]
        if target.get("type") == "object":
            node = {**target, **{k: v for k, v in node.items() if k != "$ref"}}
    desc = " ".join(str(node.get("description", "")).split())
    ref = node.get("$ref", "").rsplit("/", 1)[-1]
    from wrinkle.options import QUANTITIES

    item_ref = (node.get("items") or {}).get("$ref", "").rsplit("/", 1)[-1]
    if not desc and ref in QUANTITIES:
        desc = QUANTITIES[ref].help
    elif not desc and ref == "logrange":
        desc = "geometric range of mu_f/mu_s: min, max, number of points"
    elif not desc and item_ref in QUANTITIES:
        desc = f"values of {QUANTITIES[item_ref].help}"
    if path:
        kind = "section" if node.get("type") == "object" else _type_text(node, defs)
        out.append(f"| `{path}` | {kind} | {desc} |")
    for k, sub in (node.get("properties") or {}).items():
        _describe(sub, defs, f"{path}.{k}" if path else k, out)
    items = node.get("items")
    if isinstance(items, dict) and (items.get("properties") or "$ref" in items):
        ref = items.get("$ref", "").rsplit("/", 1)[-1]
        if items.get("properties") or defs.get(ref, {}).get("type") == "object":
            _describe(items, defs, f"{path}[]", out)
    for alt in node.get("oneOf", []):
        if alt.get("properties"):
            _describe(alt, defs, path, out)


def config_reference(schema_path) -> str:
    """``config/README.md``: every config key with its type, range and description, generated
    from the schema (and the declared ranges), so it cannot drift."""
    schema = load_schema(schema_path)
    rows = []
    _describe(schema, schema.get("$defs", {}), "", rows)
    head = [
        "# Configuration",
        "",
        "`config/config.yaml` is the paper scene; `config/scenes/*.yaml` are merged over it",
        "(`snakemake -c2 --configfile config/scenes/quick.yaml`). Copy one, edit it and pass it",
        "with `--configfile`; it is validated before anything runs, and a bad value gives one",
        "line naming the field. Generated from `workflow/schemas/config.schema.yaml` by",
        "`python -m wrinkle.config > config/README.md` (a test checks it is current).",
        "",
        "| key | type | description |",
        "|---|---|---|",
    ]
    return "\n".join(head + rows) + "\n"


if __name__ == "__main__":
    import sys

    root = Path(__file__).resolve().parents[2]
    sys.stdout.write(config_reference(root / "workflow" / "schemas" / "config.schema.yaml"))
