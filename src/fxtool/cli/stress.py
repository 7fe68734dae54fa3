"""`fxtool stress FILE --entry NAME`: adversarial inputs and a hill-climbing search for NaN/Inf/negative outputs
and the largest float32 errors of one entry, with pasteable inputs; `--fail-on` for CI, `--from-lint` to replay
the linter's numerical-hazard findings."""
from __future__ import annotations

import math
import sys

from ..codes import E_STRESS_OPTION

KIND_NAMES = ("nan", "inf", "negative", "hidden")


def add_arguments(p) -> None:
    from .common import add_report, add_source_arguments
    add_source_arguments(p)
    p.add_argument("file", help="effect file (.fx)")
    p.add_argument("--entry", required=True, help="entry point (function) to drive")
    p.add_argument("--spec", help="bench spec (TOML) giving input domains and uniform sweeps")
    p.add_argument("--budget", type=int, default=4000, help="lanes for the random search (default 4000)")
    p.add_argument("--dtype", default="float32", choices=("float32", "float64"), help="dtype under test")
    p.add_argument("--fail-on", default="", metavar="KINDS",
                   help="comma list of nan,inf,negative,hidden: exit 1 when any occurs inside the declared domain "
                        "(hidden = a NaN/Inf born inside the entry that a later saturate/min/max hides)")
    p.add_argument("--fail-on-outside", action="store_true",
                   help="--fail-on also judges the findings outside the declared domain")
    add_report(p, "the report")
    p.add_argument("--from-lint", action="store_true", help="try to reproduce the linter's hazard (H*) findings")
    p.add_argument("--gl", action="store_true", help="also replay hidden NaNs on Mesa (GLSL 330) to see if they show")
    p.add_argument("--seed", type=int, default=1, help="random seed")
    p.add_argument("--plot", metavar="FILE.png",
                   help="map where in the domain each kind of bad value occurs: the two inputs that matter most on "
                        "the axes, one panel per kind, the line each NaN/Inf is born at in the legend")


def default_domains(ports) -> dict:
    """Without a spec: the first 3-vector input whose name says `normal` (else the first) is `unit`, other
    3-vectors are hemispheres above it, scalars and other vectors range over [0, 1]."""
    from ..bench.domains import Domain
    vec3 = [p for p in ports if p.size == 3]
    normal = next((p for p in vec3 if "normal" in p.name.lower()), vec3[0] if vec3 else None)
    out = {}
    for p in ports:
        if p.semantic in ("POSITION0", "VPOS0"):
            continue
        if p is normal:
            out[p.semantic] = Domain("unit")
        elif p.size == 3 and normal is not None:
            out[p.semantic] = Domain("hemisphere", of=normal.semantic)
        else:
            out[p.semantic] = Domain("range", lo=0.0, hi=1.0)
    return out


def lint_hazards(effect, path: str):
    """The linter's numerical-hazard (H*) findings for the file: (list, source) or (None, why not)."""
    from .. import lint
    try:
        diags = lint.check(effect, select=["H"])
    except Exception as e:  # a broken rule must not stop the stress run
        return None, f"fxtool.lint.check failed: {e}"
    return [d for d in diags if d.code.startswith("H")], "fxtool.lint.check(select=['H'])"


def entry_lines(effect, fn) -> set:
    """(file, line) of every node in the entry's call tree."""
    from ..ir import nodes as N
    from ..proc.reach import reach
    out = set()
    for f in reach(effect, [fn]).functions:
        if f.body is not None:
            out.update((n.span.file, n.span.line) for n in N.walk(f.body))
    return out


def replay_lint(hazards, report: dict, lines: set) -> list:
    """A hazard is confirmed when the checked run saw a NaN/Inf first born on its source lines (a lane reports only
    its first birth, so a hazard behind an earlier one can stay unconfirmed); `reproduced` says where: "inside"
    the declared domain, "outside" it only, or "no". Findings outside the entry's call tree cannot be driven
    from it and say so."""
    import os
    out = []
    sites = report.get("hidden_nonfinite", [])
    same = lambda a, b: os.path.abspath(a) == os.path.abspath(b)  # noqa: E731
    for d in hazards:
        lo, hi = d.span.line, max(d.span.line, d.span.end_line)
        hit = [s for s in sites if lo <= s["line"] <= hi and same(s.get("file") or d.span.file, d.span.file)]
        hit.sort(key=lambda s: not s.get("in_domain", True))
        rec = {"code": d.code, "message": d.message, "file": d.span.file, "line": d.span.line,
               "column": d.span.col, "confirmed": bool(hit),
               "reproduced": ("inside" if hit[0].get("in_domain", True) else "outside") if hit else "no"}
        if hit:
            ex = hit[0]["examples"][:1] or hit[0]["visible_examples"][:1] or [{}]
            rec["evidence"] = {"site": f"{hit[0]['line']}:{hit[0]['column']}", "op": hit[0]["op"],
                               "lanes": hit[0]["lanes"], "in_domain": hit[0].get("in_domain", True),
                               "example": ex[0]}
        elif not any(same(f, d.span.file) and lo <= ln <= hi for f, ln in lines):
            rec["why_not"] = f"not in {report['entry']}'s call tree"
        elif not report.get("checked_mode"):
            rec["why_not"] = "the NumPy backend's checked mode (nan_checks) is unavailable"
        else:
            rec["why_not"] = "no adversarial or searched input produced a NaN/Inf on these lines"
        out.append(rec)
    return out


def text_report(r: dict) -> str:
    lines = [f"stress {r['entry']} ({r['dtype']}) in {r['file']}: {r['lanes']} lanes "
             f"({r['adversarial_lanes']} adversarial over {len(r['uniform_cases'])} uniform cases, "
             f"{r['search_lanes']} searched; {r['lanes_in_domain']} inside the declared domain)"]
    dom = r.get("domain") or {"inputs": {}, "uniforms": {}}
    lines.append("  domain: " + ", ".join(f"{k} {v['domain']} ({v['source']})" for part in ("inputs", "uniforms")
                                          for k, v in dom[part].items()))
    held = r.get("held_fixed") or {}
    if held.get("uniforms") or held.get("textures"):
        lines.append("  held fixed (random, seed 0; not searched): " + "; ".join(
            f"{part} {', '.join(held[part])}" for part in ("uniforms", "textures") if held.get(part)))
    for inside in (True, False):
        c = r["counts"] if inside else r["counts_outside"]
        sites = [s for s in r["hidden_nonfinite"] if s["in_domain"] == inside]
        lines.append("  inside the domain:" if inside else
                     "  outside the domain (adversarial lanes beyond it; --fail-on-outside judges these):")
        lines.append(f"    outputs: {c['nan']} NaN, {c['inf']} Inf, {c['negative']} negative")
        for kind in ("nan", "inf", "negative"):
            for ex in [e for e in r["findings"][kind] if e["in_domain"] == inside][:3]:
                lines.append(f"    {kind} at {ex['case']} [{ex['uniform_case']}]: output {ex['output']}, "
                             f"float64 {ex['reference']}")
                lines.extend("        " + t for t in ex["test_case"].splitlines())
        for s in sites:
            targets = ", ".join(f"{k}: {v}" for k, v in s["targets"].items())
            lines.append(f"    {s['kind']} born at {r['file']}:{s['line']}:{s['column']} in `{s['op'] or s['source']}` "
                         f"in {s['lanes']} lanes, {s['hidden_lanes']} hidden in the output ({targets})")
            if s["source"]:
                lines.append(f"        {s['source'].strip()}")
            for ex in s["examples"][:2]:
                lines.append(f"        e.g. {ex['case']} [{ex['uniform_case']}] -> {ex['output']}")
    if r.get("most_negative"):
        m = r["most_negative"]
        where = "" if m["in_domain"] else " (outside the domain)"
        # components that are not finite are in the report as strings ('nan', '-inf'): compare them as floats
        lowest = min(float(x) for x in m["output"] if not math.isnan(float(x)))
        lines.append(f"  most negative output {lowest!r} at {m['case']} [{m['uniform_case']}]{where} "
                     f"(float64 {m['reference']})")
        lines.extend("      " + t for t in m["test_case"].splitlines())
    if not r["checked_mode"]:
        lines.append("  (no checked mode: NaN/Inf born inside the entry and hidden later cannot be located)")
    lines.append("  largest errors against float64:")
    for ex in r["largest_errors"][:3]:
        where = "" if ex["in_domain"] else " (outside the domain)"
        lines.append(f"    {ex['abs_error']:.3e} at {ex['case']} [{ex['uniform_case']}]{where}: output {ex['output']}, "
                     f"float64 {ex['reference']}")
        lines.extend("      " + t for t in ex["test_case"].splitlines())
    if r.get("from_lint") is not None:
        lines.append(f"  lint hazards ({r['lint_source']}):")
        if not r["from_lint"]:
            lines.append("    none reported")
        for h in r["from_lint"]:
            state = {"inside": "reproduced inside the domain", "outside": "reproduced only outside the domain",
                     "no": "not reproduced"}[h["reproduced"]]
            lines.append(f"    {h['code']} {h['file']}:{h['line']}:{h['column']} {state}: {h['message']}")
            if h.get("evidence"):
                lines.append(f"      {h['evidence']['lanes']} lanes, e.g. {h['evidence']['example'].get('case', '')}")
            elif h.get("why_not"):
                lines.append(f"      {h['why_not']}")
    elif r.get("lint_source"):
        lines.append(f"  --from-lint: {r['lint_source']}")
    if r["fail_on"]:
        scope = "inside and outside the domain" if r["fail_on_outside"] else "inside the domain"
        lines.append(f"  fail-on {','.join(r['fail_on'])} ({scope}): {'FAILED' if r['failed'] else 'ok'}")
    return "\n".join(lines)


def start_up() -> None:
    """The front end, imported and its parser built during a fresh process's start-up (cli._start_up)."""
    from .common import warm_front_end
    warm_front_end()


def run(args) -> int:
    from .common import check_output_path, load_effect, require_extra, usage_error, write_report
    if args.gl:
        require_extra("gl", "--gl")
    if args.plot:
        require_extra("plot", "--plot")
    check_output_path(args.report, "--report")
    check_output_path(args.plot, "--plot")
    from ..diagnostics import FxError
    from ..bench.checked import probe_factory
    from ..bench.core import input_sizes
    from ..bench.declared import declared_domains
    from ..bench.entry import bind_sweep, entry_inputs, entry_uniforms, find_entry, scalar_float_uniforms
    from ..bench.report import Progress
    from ..bench.runners import NumpyRunner
    from ..bench.spec import load_spec
    from ..bench.stress import run_stress
    kinds = [k.strip().lower() for k in args.fail_on.split(",") if k.strip()]
    bad = [k for k in kinds if k not in KIND_NAMES]
    if bad:
        raise usage_error(E_STRESS_OPTION, f"--fail-on: unknown kind(s) {', '.join(bad)} (use {', '.join(KIND_NAMES)})")
    if args.budget < 0:
        raise usage_error(E_STRESS_OPTION, "--budget must be >= 0")
    if args.fail_on_outside and not kinds:
        raise usage_error(E_STRESS_OPTION, "--fail-on-outside extends --fail-on KINDS, which is missing")
    spec = load_spec(args.spec) if args.spec else None
    effect = load_effect(args, args.file, spec.defines if spec else None)
    fn = find_entry(effect, args.entry)
    ports = entry_inputs(fn, pack_matrix=effect.pack_matrix)
    domains = dict(spec.inputs) if spec else default_domains(ports)
    sizes = input_sizes(ports, domains, args.entry)
    sweep = bind_sweep(effect, [fn], spec.uniforms if spec else {})
    output, comps = (spec.output, spec.components) if spec else ("COLOR0", 0)
    f32 = NumpyRunner(effect, args.entry, args.dtype, output, comps, ports=ports)
    f64 = NumpyRunner(effect, args.entry, "float64", output, comps, ports=ports)
    probe = probe_factory(effect, args.entry, args.dtype, ports)
    gl = None
    if args.gl:
        try:
            from ..bench.gl import GLRunner
            gl = GLRunner(effect, args.entry, output, comps, ports=ports, size=64)
        except FxError as e:
            sys.stderr.write(f"fxtool stress: --gl unavailable: {e.diagnostics[0].message}\n")
    declared = declared_domains(ports, entry_uniforms(effect, fn), spec)
    report = run_stress(f32, f64, domains, sizes, sweep, scalar_float_uniforms(effect, fn), args.budget,
                        args.seed, probe=probe, gl=gl, progress=Progress(None), declared=declared)
    report = {"schema": report.pop("schema"), "file": args.file, "entry": args.entry, **report}
    # uniforms without an initializer and textures that nothing sweeps: the runners fill them (bench.runners)
    swept = {name for case in sweep for name in case}
    report["held_fixed"] = {"uniforms": sorted(k for k in f32.fill_uniforms if k not in swept),
                            "textures": sorted(f32.textures)}
    report["fail_on"] = kinds
    report["fail_on_outside"] = bool(args.fail_on_outside)
    report["from_lint"] = None
    report["lint_source"] = None
    if args.from_lint:
        hazards, source = lint_hazards(effect, args.file)
        report["lint_source"] = source
        if hazards is not None:
            report["from_lint"] = replay_lint(hazards, report, entry_lines(effect, fn))
    judged = [s for s in report["hidden_nonfinite"] if s["in_domain"] or args.fail_on_outside]
    counts = {k: report["counts"][k] + (report["counts_outside"][k] if args.fail_on_outside else 0)
              for k in report["counts"]}
    counts["hidden"] = sum(s["hidden_lanes"] for s in judged)
    report["failed"] = any(counts.get(k, 0) > 0 for k in kinds)
    print(text_report(report))
    if args.report:
        write_report(args.report, report)
    if args.plot:
        import numpy as np

        from ..bench.adversarial import uniform_cases
        from ..bench.plots import stress_lanes, stress_plot
        lanes = stress_lanes(f32, probe, domains, sizes, uniform_cases(sweep, scalar_float_uniforms(effect, fn)),
                             max(2000, args.budget), np.random.default_rng(args.seed))
        stress_plot(lanes, args.plot, f"stress {args.entry} ({args.dtype}) in {args.file}")
    return 1 if report["failed"] else 0

