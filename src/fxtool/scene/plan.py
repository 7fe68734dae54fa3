"""Planning a scene: the define combinations to build per effect file, merged by the cheap text test only.

The planner never enumerates the permutation space: sizes and excluded counts are computed by arithmetic
(inclusion–exclusion over the `exclude` rules), and only the axes the effect mentions (scene.scan) are
enumerated, so time and memory follow the variants kept. A define the effect never mentions takes one
representative value (the first that no exclude rule forbids); its other values are reported as merged.
"""
from __future__ import annotations

import fnmatch
import hashlib
import itertools
import json
import re
from dataclasses import dataclass, field

from .manifest import GLSL_TARGETS, Manifest
from .scan import scan

_SAFE = re.compile(r"[^A-Za-z0-9._=,+-]")
MAX_NAME = 64


@dataclass
class Variant:
    """One preprocessed form of one effect file, with its fixed uniforms and the passes selected from it."""
    file: str  # absolute path
    effect: str  # relative to the manifest
    rest: dict  # the values of the defines the effect never mentions (shared between variants)
    shown: dict  # the defines the effect mentions (name -> value, None = not defined): its identity
    uniforms: dict
    uniform_spans: dict
    name: str  # the output folder
    selections: list = field(default_factory=list)  # [(technique globs, pass globs)]
    scanned: list = field(default_factory=list)  # [(technique, pass)] the text scan selects

    @property
    def defines(self) -> dict:
        """Everything the front end gets: name -> value."""
        d = dict(self.rest)
        d.update((k, v) for k, v in self.shown.items() if v is not None)
        return d


@dataclass
class Plan:
    manifest: Manifest
    variants: list
    counts: dict  # in outputs (pass x target): requested, excluded, merged, unique
    skipped: list  # {"what", "reason"}
    scans: dict  # file -> Scan

    def outputs(self):
        """(variant, technique, pass, target) as the text scan sees the effects, in build order."""
        for v in self.variants:
            for t, p in v.scanned:
                for target in self.manifest.targets:
                    yield v, t, p, target


def canonical(value) -> str:
    return json.dumps(value, sort_keys=True, separators=(",", ":"))


def variant_name(shown: dict, uniforms: dict) -> str:
    """`default`, or `FOG=1,SHADOWS=0,g_NumLights=2`; a hash replaces what is too long or not path-safe."""
    parts = [f"{k}={v}" for k, v in shown.items() if v is not None]

    def flat(v):
        if isinstance(v, list):
            return "_".join(flat(x) for x in v)
        return str(v).lower() if isinstance(v, bool) else repr(v) if isinstance(v, float) else str(v)
    parts += [f"{k}={flat(v)}" for k, v in sorted(uniforms.items())]
    if not parts:
        return "default"
    raw = ",".join(parts)
    safe = _SAFE.sub("-", raw)
    if safe == raw and len(raw) <= MAX_NAME and not raw.startswith("."):
        return raw
    ident = repr((tuple(shown.items()), canonical(uniforms) if uniforms else ""))
    digest = hashlib.blake2b(ident.encode(), digest_size=5).hexdigest()
    return safe[:MAX_NAME - 11].lstrip(".") + "~" + digest


def _excluded_count(axes: dict, rules: list) -> int:
    """How many combinations of `axes` match at least one rule (inclusion–exclusion, exact)."""
    total = 0

    def size(fixed: dict) -> int:
        n = 1
        for name, vals in axes.items():
            n *= 1 if name in fixed else len(vals)
        return n

    def walk(start: int, fixed: dict, depth: int):
        nonlocal total
        for i in range(start, len(rules)):
            merged = dict(fixed)
            if any(merged.setdefault(k, v) != v for k, v in rules[i].items()):
                continue  # contradictory rules: an empty intersection
            total += size(merged) if depth % 2 == 0 else -size(merged)
            walk(i + 1, merged, depth + 1)
    walk(0, {}, 0)
    return total


def _representative(free: list, axes: dict, rules: list):
    """The first assignment of the `free` axes (in order) that matches none of `rules`, or None."""
    if not rules:
        return {n: axes[n][0] for n in free}
    chosen: dict = {}

    def blocked():
        return any(all(k in chosen and chosen[k] == v for k, v in r.items()) for r in rules)

    def dfs(i):
        if blocked():
            return False
        if i == len(free):
            return True
        for v in axes[free[i]]:
            chosen[free[i]] = v
            if dfs(i + 1):
                return True
        del chosen[free[i]]
        return False
    return dict(chosen) if dfs(0) else None


def combinations(axes: dict, rules: list, mentions) -> tuple:
    """(kept combinations as (mentioned part, the free axes' values) pairs, excluded count, merged count)."""
    kept_axes = [n for n in axes if mentions(n)]
    free = [n for n in axes if not mentions(n)]
    total = 1
    for vals in axes.values():
        total *= len(vals)
    excluded = _excluded_count(axes, rules)
    split = [({k: v for k, v in r.items() if k in kept_axes}, {k: v for k, v in r.items() if k not in kept_axes})
             for r in rules]
    kept = []
    plain = [part for part, rest in split if not rest]  # rules on mentioned axes only
    mixed = [(part, rest) for part, rest in split if rest]
    rep0 = _representative(free, axes, [])  # shared by every combination no mixed rule touches
    for combo in itertools.product(*(axes[n] for n in kept_axes)):
        mentioned = dict(zip(kept_axes, combo))
        if any(all(mentioned[k] == v for k, v in part.items()) for part in plain):
            continue
        rep = rep0
        if mixed:
            relevant = [rest for part, rest in mixed if all(mentioned[k] == v for k, v in part.items())]
            rep = _representative(free, axes, relevant) if relevant else rep0
            if rep is None:
                continue
        kept.append((mentioned, rep))
    return kept, excluded, total - excluded - len(kept)


def plan(manifest: Manifest) -> Plan:
    """The variants to build: one per effect file, mentioned-define combination and fixed-uniform set."""
    scans: dict = {}
    by_key: dict = {}
    counts = {"requested": 0, "excluded": 0, "merged": 0, "unique": 0}
    skipped: list = []
    n_targets = len(manifest.targets)
    for entry in manifest.entries:
        for f in entry.files:
            s = scans.get(f)
            if s is None:
                s = scans[f] = scan(f, manifest.include_dirs)
            effect = manifest.rel(f)
            selected = [(t, p) for t, ps in s.techniques for p in ps
                        if any(fnmatch.fnmatchcase(t, g) for g in entry.techniques)
                        and any(fnmatch.fnmatchcase(p, g) for g in entry.passes)]
            for t, ps in s.techniques:
                if not any(fnmatch.fnmatchcase(t, g) for g in entry.techniques):
                    _skip(skipped, f"{effect}: technique {t}", "not selected by the manifest")
            kept, excluded, merged = combinations(entry.axes, entry.excludes, s.mentions)
            units = len(selected) * n_targets
            counts["excluded"] += excluded * units
            counts["merged"] += merged * units
            counts["requested"] += (excluded + merged + len(kept)) * units
            for name in entry.axes:
                if not s.mentions(name) and len(entry.axes[name]) > 1:
                    _skip(skipped, f"{effect}: define {name}",
                          "never mentioned by the effect or its includes: its values give the same code")
            if excluded:
                _skip(skipped, f"{effect}: [[effect]] #{entry.index + 1} exclude",
                      f"{excluded} define combination(s) excluded by the manifest")
            ukey = canonical(entry.uniforms)
            rest_of: dict = {}  # id(representative) -> its defined values, shared by the variants using it
            for mentioned, rep in kept:
                key = (f, tuple(mentioned.items()), ukey)
                v = by_key.get(key)
                if v is None:
                    rest = rest_of.get(id(rep))
                    if rest is None:
                        rest = rest_of[id(rep)] = {k: x for k, x in rep.items() if x is not None}
                    v = by_key[key] = Variant(f, effect, rest, mentioned, entry.uniforms, entry.uniform_spans,
                                              variant_name(mentioned, entry.uniforms))
                v.selections.append((entry.techniques, entry.passes))
                new = [tp for tp in selected if tp not in v.scanned]
                v.scanned.extend(new)
                counts["unique"] += len(new) * n_targets
                counts["merged"] += (len(selected) - len(new)) * n_targets  # requested twice
        _check_selection(manifest, entry, scans)
    _check_names(by_key.values())
    return Plan(manifest, list(by_key.values()), counts, skipped, scans)


def _check_selection(manifest: Manifest, entry, scans: dict) -> None:
    """E0910: a technique or pass glob the manifest gives that matches nothing in any of the entry's files."""
    from ..codes import M_SELECT
    from ..diagnostics import error
    found = [(t, ps) for f in entry.files for t, ps in scans[f].techniques]
    where = entry.pattern
    if entry.techniques_span is not None:
        names = sorted({t for t, _ in found})
        for g in entry.techniques:
            if not any(fnmatch.fnmatchcase(t, g) for t in names):
                raise error(M_SELECT, f"technique '{g}' matches no technique of {where} ({_listed(names)})",
                            entry.techniques_span)
    if entry.passes_span is not None:
        names = sorted({p for t, ps in found for p in ps if any(fnmatch.fnmatchcase(t, g) for g in entry.techniques)})
        for g in entry.passes:
            if not any(fnmatch.fnmatchcase(p, g) for p in names):
                raise error(M_SELECT, f"pass '{g}' matches no pass of the techniques selected in {where} "
                                      f"({_listed(names)})", entry.passes_span)


def _listed(names: list) -> str:
    if not names:
        return "it has none"
    shown = ", ".join(names[:8])
    return f"it has {shown}" + (f" and {len(names) - 8} more" if len(names) > 8 else "")


def _check_names(variants):
    """Two forms of one effect must not share an output folder (possible only through the hash cut)."""
    seen: dict = {}
    for v in variants:
        k = (v.file, v.name)
        if k in seen and seen[k] is not v:  # pragma: no cover - a 40-bit hash collision
            v.name += "~" + str(len(seen))
        seen[k] = v


def _skip(skipped: list, what: str, reason: str):
    rec = {"what": what, "reason": reason}
    if rec not in skipped:
        skipped.append(rec)


def glsl_targets(manifest: Manifest) -> list:
    return [t for t in manifest.targets if t in GLSL_TARGETS]
