"""Effect reflection: techniques, passes, uniforms, samplers and functions as a JSON-ready dict, and as text."""
from __future__ import annotations

from ..ir import nodes as N
from .constfold import const_value, static_value


def _value(v):
    """A JSON-ready form of a state value, annotation value or default."""
    if isinstance(v, N.Variable):
        return {"ref": v.name}
    if isinstance(v, N.ShaderBinding):
        return {"compile": v.profile, "entry": v.function.name, "args": [_value(a) for a in v.args]}
    if isinstance(v, N.Index) and isinstance(v.base, N.VarRef) and const_value(v.index) is not None:
        return {"ref": v.base.var.name, "index": const_value(v.index)}
    if isinstance(v, N.Expr):
        while isinstance(v, N.Convert) and const_value(v) is None:
            v = v.expr
        if isinstance(v, N.VarRef):
            return {"ref": v.var.name}
        c = static_value(v)
        if c is not None:
            return list(c) if isinstance(c, tuple) else c
        return {"expr": _expr_text(v),
                "reads": sorted({n.var.name for n in N.walk(v) if isinstance(n, N.VarRef)})}
    if isinstance(v, tuple):
        return list(v)
    return v


def _state(s: N.StateAssignment):
    """A state's evaluated value; `<arr[1]>` keeps its element index."""
    if isinstance(s.expr, N.Index):
        return _value(s.expr)
    return _value(s.value)


def _expr_text(e: N.Expr) -> str:
    return f"<expression at {e.span.file}:{e.span.line}:{e.span.col}>"


def _default(g: N.Variable):
    if g.init is None:
        return None
    c = static_value(g.init)
    if c is not None:
        return list(c) if isinstance(c, tuple) else c
    return {"preshader": True, "reads": sorted({n.var.name for n in N.walk(g.init) if isinstance(n, N.VarRef)})}


def _binding(b):
    if b is None:
        return None
    return {"profile": b.profile, "entry": b.function.name, "args": [_value(a) for a in b.args]}


def shader_choices(p: N.Pass) -> dict:
    """A pass's indexed shader arrays: every element, the one built (`chosen`, the index value) and why
    (`chosen_by`: "set", "initial value" of the index variable, or "constant"), keyed like the bindings."""
    return {stage + "_shader": {"array": c.array.name, "index": _value(c.index), "chosen": c.value,
                                "chosen_by": c.chosen_by,
                                "choices": [_binding(b) if isinstance(b, N.ShaderBinding) else
                                            ("asm" if isinstance(b, N.AsmShader) else None) for b in c.choices]}
            for stage, c in p.choices.items()}


def effect_to_dict(effect: N.Effect, fixed=None) -> dict:
    """The reflection; `fixed`: the uniforms --set fixed (name -> value), listed under `fixed_uniforms`."""
    def ann(lst):
        return {a.name: _value(a.value) for a in lst}

    def sem(s):
        return str(s) if s is not None else None

    uniforms, statics, samplers, textures = [], [], [], []
    for g in effect.globals:
        tname = type(g.type).__name__
        rec = {"name": g.name, "type": str(g.type), "semantic": sem(g.semantic), "annotations": ann(g.annotations),
               "line": g.span.line}
        if tname == "SamplerType":
            rec.update(texture=g.texture.name if g.texture else None, register=g.register,
                       states={s.name: _state(s) for s in g.states})
            rec.pop("semantic")
            samplers.append(rec)
        elif tname == "TextureType":
            textures.append(rec)
        elif g.is_uniform:
            rec.update(default=_default(g), register=g.register,
                       storage=sorted(s for s in g.storage if s in ("row_major", "column_major", "shared", "extern")))
            uniforms.append(rec)
        else:
            rec.update(default=_default(g), const=g.is_const)
            statics.append(rec)

    techniques = []
    for t in effect.techniques:
        passes = []
        for p in t.passes:
            passes.append({
                "name": p.name, "annotations": ann(p.annotations),
                "vertex_shader": _binding(p.vertex_shader), "pixel_shader": _binding(p.pixel_shader),
                "states": {s.name + (f"[{s.index}]" if s.index is not None else ""): _state(s)
                           for s in p.states if s.key not in ("vertexshader", "pixelshader")},
            })
            if p.choices:
                passes[-1]["shader_choices"] = shader_choices(p)
            if p.asm:
                passes[-1]["assembly"] = sorted(stage + "_shader" for stage in p.asm)
        techniques.append({"name": t.name, "annotations": ann(t.annotations), "passes": passes})

    functions = []
    for f in effect.functions:
        functions.append({
            "name": f.name, "signature": f.signature, "return_type": str(f.return_type),
            "return_semantic": sem(f.return_semantic), "defined": f.body is not None, "line": f.span.line,
            "params": [{"name": p.name, "type": str(p.type), "direction": p.direction,
                        "uniform": "uniform" in p.storage, "semantic": sem(p.semantic)} for p in f.params],
        })
    structs = [{"name": s.name, "fields": [{"name": f.name, "type": str(f.type), "semantic": sem(f.semantic)}
                                           for f in s.fields]} for s in effect.structs]
    from .entries import stage_entries
    entries = [{"name": f.name, "stage": stage} for f, stage in stage_entries(effect)] if not techniques else []
    out = {"file": effect.filename, "pack_matrix": effect.pack_matrix, "techniques": techniques, "entries": entries,
           "uniforms": uniforms, "statics": statics, "textures": textures, "samplers": samplers,
           "structs": structs, "functions": functions}
    if fixed:
        out["fixed_uniforms"] = {k: list(v) if isinstance(v, tuple) else v for k, v in fixed.items()}
    return out


def format_text(d: dict) -> str:
    out = [f"effect {d['file']}"]

    def fmt(v):
        if isinstance(v, str):
            return v
        import json  # only for non-string annotation values
        return json.dumps(v)

    def call(b):
        return f"{b['entry']}({', '.join(fmt(a) for a in b['args'])})  [{b['profile']}]"

    for t in d["techniques"]:
        out.append(f"technique {t['name']}" + (f"  {fmt(t['annotations'])}" if t["annotations"] else ""))
        for p in t["passes"]:
            out.append(f"  pass {p['name']}")
            for stage in ("vertex_shader", "pixel_shader"):
                b = p[stage]
                if b:
                    out.append(f"    {stage.replace('_', ' ')}: {call(b)}")
                ch = p.get("shader_choices", {}).get(stage)
                if ch:
                    index = ch["index"]["ref"] if isinstance(ch["index"], dict) and "ref" in ch["index"] else "..."
                    out.append(f"      = {ch['array']}[{index}], index {ch['chosen']} ({ch['chosen_by']}) of: "
                               + "; ".join(call(c) if isinstance(c, dict) else str(c) for c in ch["choices"]))
            for k, v in p["states"].items():
                out.append(f"    {k} = {fmt(v)}")
    if d.get("entries"):
        out.append("stage entries (no techniques)")
        for e in d["entries"]:
            out.append(f"  {e['stage']} shader {e['name']}")
    if d["uniforms"]:
        out.append("uniforms")
        for u in d["uniforms"]:
            line = f"  {u['type']} {u['name']}"
            if u["semantic"]:
                line += f" : {u['semantic']}"
            if u["default"] is not None:
                line += f" = {fmt(u['default'])}"
            if u["annotations"]:
                line += f"  {fmt(u['annotations'])}"
            out.append(line)
    if d.get("fixed_uniforms"):
        out.append("fixed uniforms (--set: folded as constants)")
        for k, v in d["fixed_uniforms"].items():
            out.append(f"  {k} = {fmt(v)}")
    if d["statics"]:
        out.append("statics")
        for u in d["statics"]:
            out.append(f"  {u['type']} {u['name']}" + (f" = {fmt(u['default'])}" if u["default"] is not None else ""))
    if d["textures"]:
        out.append("textures")
        for u in d["textures"]:
            out.append(f"  {u['type']} {u['name']}" + (f"  {fmt(u['annotations'])}" if u["annotations"] else ""))
    if d["samplers"]:
        out.append("samplers")
        for s in d["samplers"]:
            out.append(f"  {s['type']} {s['name']}  texture={s['texture']}  {fmt(s['states'])}")
    if d["functions"]:
        out.append("functions")
        for f in d["functions"]:
            out.append(f"  {f['signature']}" + (f" : {f['return_semantic']}" if f["return_semantic"] else "")
                       + ("" if f["defined"] else "  (declared only)"))
    return "\n".join(out)
