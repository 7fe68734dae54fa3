"""JSON Schemas of `fxtool bench --json` (fxtool.bench/1) and `fxtool stress --json` (fxtool.stress/1)."""
from __future__ import annotations

_NUM = {"type": ["number", "string"]}  # non-finite floats are written as the strings "nan", "inf", "-inf"
_OPT_NUM = {"type": ["number", "string", "null"]}
_VALUE = {"anyOf": [_NUM, {"type": "array"}]}
_LANE = {"type": "object", "additionalProperties": _VALUE}

_ERRORS = {
    "type": "object", "additionalProperties": False,
    "required": ["lanes", "finite_lanes", "nan", "inf", "negative", "reference_nonfinite", "max_abs", "max_rel",
                 "p999_abs", "ulp_median", "ulp_max"],
    "properties": {k: {"type": "integer"} for k in ("lanes", "finite_lanes", "nan", "inf", "negative",
                                                    "reference_nonfinite")}
    | {k: _OPT_NUM for k in ("max_abs", "max_rel", "p999_abs", "ulp_median", "ulp_max")},
}

BENCH_SCHEMA = {
    "$schema": "https://json-schema.org/draft/2020-12/schema", "title": "fxtool bench result",
    "type": "object", "additionalProperties": False,
    "required": ["schema", "spec", "effect", "reference", "samples", "runs", "seed", "output", "domains", "sweep",
                 "backends", "results", "skipped"],
    "properties": {
        "schema": {"const": "fxtool.bench/1"}, "spec": {"type": "string"}, "effect": {"type": "string"},
        "reference": {"type": "string"}, "samples": {"type": "integer"}, "runs": {"type": "integer"},
        "seed": {"type": "integer"}, "output": {"type": "string"},
        "domains": {"type": "object", "additionalProperties": {"type": "string"}},
        "sweep": {"type": "array", "items": _LANE},
        "backends": {"type": "array", "items": {"enum": ["numpy", "gl"]}},
        "results": {"type": "array", "items": {
            "type": "object", "additionalProperties": False,
            "required": ["backend", "entry", "label", "reference", "dtype", "lanes_timed", "runs", "times_s",
                         "time_per_sample_s", "speed_vs_reference", "errors", "worst", "device"],
            "properties": {
                "backend": {"enum": ["numpy", "gl"]}, "entry": {"type": "string"}, "label": {"type": "string"},
                "reference": {"type": "string"}, "dtype": {"type": "string"}, "device": {"type": "string"},
                "lanes_timed": {"type": "integer"}, "runs": {"type": "integer"},
                "times_s": {"type": "array", "items": {"type": "number"}},
                "time_per_sample_s": {"type": "number"}, "speed_vs_reference": {"type": ["number", "null"]},
                "errors": _ERRORS,
                "worst": {"anyOf": [{"type": "null"}, {
                    "type": "object", "additionalProperties": False,
                    "required": ["inputs", "uniforms", "output", "reference"],
                    "properties": {"inputs": _LANE, "uniforms": _LANE, "output": {"type": "array"},
                                   "reference": {"type": "array"}}}]}}}},
        "skipped": {"type": "array", "items": {
            "type": "object", "additionalProperties": False, "required": ["backend", "entry", "reason"],
            "properties": {"backend": {"type": "string"}, "entry": {"type": "string"}, "reason": {"type": "string"}}}},
    },
}

_RECORD = {
    "type": "object", "additionalProperties": False,
    "required": ["case", "uniform_case", "inputs", "uniforms", "output", "reference", "abs_error", "test_case",
                 "in_domain"],
    "properties": {"case": {"type": "string"}, "uniform_case": {"type": "string"}, "inputs": _LANE,
                   "uniforms": _LANE, "output": {"type": "array"}, "reference": {"type": "array"},
                   "abs_error": _NUM, "test_case": {"type": "string"}, "in_domain": {"type": "boolean"}},
}

_DOMAINS = {"type": "object", "additionalProperties": {
    "type": "object", "additionalProperties": False, "required": ["domain", "source"],
    "properties": {"domain": {"type": "string"}, "source": {"enum": ["spec", "annotation", "name", "default"]}}}}
_COUNTS = {"type": "object", "additionalProperties": False, "required": ["nan", "inf", "negative"],
           "properties": {k: {"type": "integer"} for k in ("nan", "inf", "negative")}}

STRESS_SCHEMA = {
    "$schema": "https://json-schema.org/draft/2020-12/schema", "title": "fxtool stress report",
    "type": "object", "additionalProperties": False,
    "required": ["schema", "file", "entry", "dtype", "budget", "seed", "domain", "adversarial_lanes", "search_lanes",
                 "lanes", "lanes_in_domain", "uniform_cases", "counts", "counts_outside", "findings", "largest_errors",
                 "search_best", "most_negative", "hidden_nonfinite", "checked_mode", "fail_on", "fail_on_outside",
                 "failed", "from_lint", "lint_source", "held_fixed"],
    "properties": {
        "schema": {"const": "fxtool.stress/1"}, "file": {"type": "string"}, "entry": {"type": "string"},
        "held_fixed": {"type": "object", "additionalProperties": False, "required": ["uniforms", "textures"],
                       "properties": {k: {"type": "array", "items": {"type": "string"}}
                                      for k in ("uniforms", "textures")}},
        "dtype": {"type": "string"}, "budget": {"type": "integer"}, "seed": {"type": "integer"},
        "domain": {"type": "object", "additionalProperties": False, "required": ["inputs", "uniforms"],
                   "properties": {"inputs": _DOMAINS, "uniforms": _DOMAINS}},
        "adversarial_lanes": {"type": "integer"}, "search_lanes": {"type": "integer"}, "lanes": {"type": "integer"},
        "lanes_in_domain": {"type": "integer"},
        "uniform_cases": {"type": "array", "items": {"type": "string"}},
        "counts": _COUNTS, "counts_outside": _COUNTS,
        "findings": {"type": "object", "additionalProperties": False, "required": ["nan", "inf", "negative"],
                     "properties": {k: {"type": "array", "items": _RECORD} for k in ("nan", "inf", "negative")}},
        "largest_errors": {"type": "array", "items": _RECORD},
        "most_negative": {"anyOf": [{"type": "null"}, _RECORD]},
        "search_best": {"type": "array", "items": {
            "type": "object", "additionalProperties": False, "required": ["uniforms", "max_error", "inputs"],
            "properties": {"uniforms": _LANE, "max_error": _NUM, "inputs": _LANE}}},
        "hidden_nonfinite": {"type": "array", "items": {
            "type": "object", "additionalProperties": False,
            "required": ["file", "line", "column", "in_domain", "source", "op", "kind", "lanes", "hidden_lanes",
                         "examples", "visible_examples", "targets"],
            "properties": {
                "file": {"type": "string"}, "line": {"type": "integer"}, "column": {"type": "integer"},
                "in_domain": {"type": "boolean"},
                "source": {"type": "string"}, "op": {"type": "string"}, "kind": {"type": "string"},
                "lanes": {"type": "integer"}, "hidden_lanes": {"type": "integer"},
                "examples": {"type": "array", "items": {"type": "object", "required": ["case", "uniform_case",
                                                                                       "output", "test_case"]}},
                "visible_examples": {"type": "array", "items": {"type": "object"}},
                "targets": {"type": "object", "additionalProperties": {"type": "string"}}}}},
        "checked_mode": {"type": "boolean"}, "fail_on": {"type": "array", "items": {"type": "string"}},
        "fail_on_outside": {"type": "boolean"},
        "failed": {"type": "boolean"},
        "from_lint": {"anyOf": [{"type": "null"}, {"type": "array", "items": {
            "type": "object", "required": ["code", "message", "file", "line", "column", "confirmed", "reproduced"],
            "properties": {"reproduced": {"enum": ["inside", "outside", "no"]}}}}]},
        "lint_source": {"type": ["string", "null"]},
    },
}
