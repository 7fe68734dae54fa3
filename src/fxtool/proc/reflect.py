"""Effect reflection: techniques, passes, uniforms, samplers and functions as a JSON-ready dict, and as text."""
from __future__ import annotations

import json

from ..ir import nodes as N
from .constfold import const_value, static_value
from .script import annotation_script, effect_script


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


# What the application supplies for a stage a pass leaves to D3D9's fixed function (schema: docs/design.md).
FIXED_FUNCTION_SUPPLIES = {
    "vertex": ("D3D9 fixed-function vertex processing: the application transforms each vertex to clip space "
               "(the transforms states, or vertices given already transformed), lights it into COLOR0/COLOR1 "
               "(the lighting states) and makes the texture coordinates (texture_coordinates), producing the "
               "outputs listed"),
    "pixel": ("D3D9 fixed-function texture blending: each texture stage n combines Texture[n] with the "
              "interpolated diffuse and specular colours as its ColorOp/ColorArg and AlphaOp/AlphaArg states say, "
              "then fog is applied; the result is COLOR0"),
}
FIXED_FUNCTION_CAUSES = {
    "null": "{state} = NULL in the pass",
    "unset": ("the pass sets no {state}: the device's shader when the pass begins (D3DX keeps what an earlier "
              "pass set; none: fixed function)"),
}


def fixed_function(p: N.Pass) -> dict:
    """Each stage of `p` without a programmable shader (D3D9's fixed function), keyed "vertex"/"pixel": `cause`,
    `application_supplies`, `outputs` (the semantics that stage must produce for the other one) and `states` (the
    pass's fixed-function states that drive it, grouped: transforms, lighting, texture_stages, ...). Stages
    with an asm shader or an indexed shader array are not fixed function (they are diagnosed where built)."""
    from ..ir.states import fixed_function_group
    from .interface import of_binding
    out = {}
    keys = {s.key for s in p.states}
    for stage, state in (("vertex", "VertexShader"), ("pixel", "PixelShader")):
        if getattr(p, stage + "_shader") is not None or stage in p.asm or stage in p.choices:
            continue
        groups: dict = {}
        for s in p.states:
            g = fixed_function_group(stage, s.name)
            if g is not None:
                groups.setdefault(g, {})[s.name + (f"[{s.index}]" if s.index is not None else "")] = _state(s)
        if stage == "pixel":
            outputs = ["COLOR0"]
        elif p.pixel_shader is not None:
            ins = of_binding(p.pixel_shader).inputs
            outputs = ["POSITION0"] + [x.semantic for x in ins if x.sem is not None and
                                       x.sem.name not in ("VPOS", "VFACE", "POSITION")]
        else:  # for fixed-function texture blending: the colours and each stage's texture coordinates
            outputs = ["POSITION0", "COLOR0"] + (["COLOR1"] if "specularenable" in keys else [])
            outputs += [f"TEXCOORD{n}" for n in _texture_coordinate_sets(p)]
        cause = FIXED_FUNCTION_CAUSES["null" if state.lower() in keys else "unset"].format(state=state)
        out[stage] = {"cause": cause, "application_supplies": FIXED_FUNCTION_SUPPLIES[stage],
                      "outputs": list(dict.fromkeys(outputs)), "states": groups}
    return out


def _texture_coordinate_sets(p: N.Pass) -> list:
    """The texture coordinate sets a pass's fixed-function texture stages read: TexCoordIndex[n] (its low
    bits), stage n where it is not set."""
    from ..ir.states import fixed_function_group
    stages = sorted({s.index or 0 for s in p.states if fixed_function_group("pixel", s.name) in
                     ("texture_stages", "textures")})
    index = {s.index or 0: s.value for s in p.states if s.key == "texcoordindex"}
    sets = [index[n] & 0xFFFF if isinstance(index.get(n), int) and not isinstance(index.get(n), bool) else n
            for n in stages]
    return sorted(set(sets))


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
            passes[-1]["script"] = [c.as_json() for c in annotation_script(effect, p.annotations)]
            if p.choices:
                passes[-1]["shader_choices"] = shader_choices(p)
            if p.asm:
                passes[-1]["assembly"] = sorted(stage + "_shader" for stage in p.asm)
            ff = fixed_function(p)
            if ff:
                passes[-1]["fixed_function"] = ff
        techniques.append({"name": t.name, "annotations": ann(t.annotations), "passes": passes,
                           "script": [c.as_json() for c in annotation_script(effect, t.annotations)]})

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
    _add_d3d9_registers(effect, uniforms, samplers)
    out = {"file": effect.filename, "pack_matrix": effect.pack_matrix, "techniques": techniques, "entries": entries,
           "uniforms": uniforms, "statics": statics, "textures": textures, "samplers": samplers,
           "structs": structs, "functions": functions,
           "script": [c.as_json() for c in effect_script(effect)]}  # SAS scripts: proc/script.py
    if fixed:
        out["fixed_uniforms"] = {k: list(v) if isinstance(v, tuple) else v for k, v in fixed.items()}
    return out


# --------------------------------------------------------------------------- D3D9 constant registers (SM 1-3)
def _packing(g: N.Variable, pack_matrix: str) -> str:
    return next((p for p in ("row_major", "column_major") if p in g.storage), pack_matrix)


def register_count(t, packing: str = "column_major") -> int:
    """Float constant registers a value of type `t` takes as fxc lays it out for SM 1-3: a scalar or vector one,
    a matrix one per column (column_major) or per row (row_major), an array its size times its element's, a
    struct its fields' sum (each field starts a register, packed as declared); 0 for objects."""
    from ..ir.types import ArrayType, NumericType, StructType
    if isinstance(t, NumericType):
        if t.is_matrix:
            return t.rows if packing == "row_major" else t.cols
        return 1
    if isinstance(t, ArrayType):
        return (t.size or 0) * register_count(t.elem, packing)
    if isinstance(t, StructType):
        return sum(register_count(f.type, f.packing or packing) for f in t.fields)
    return 0


def _register_span(t, path, packing: str) -> tuple:
    """(first, last) register, from the value's first, that reading `path` (proc.reads) of a value of type `t`
    touches as fxc lays values out for SM 1-3: an array element only its own registers, a matrix component its
    column's (column_major) or row's (row_major), a struct field its own; a dynamic index the whole array."""
    from ..ir.types import ArrayType, NumericType, StructType
    whole = (0, register_count(t, packing) - 1)
    if not path:
        return whole
    (kind, *arg), rest = path[0], path[1:]
    if isinstance(t, ArrayType) and kind == "i":
        if arg[0] is None:
            return whole
        step = register_count(t.elem, packing)
        lo, hi = _register_span(t.elem, rest, packing)
        return arg[0] * step + lo, arg[0] * step + hi
    if isinstance(t, StructType) and kind == "f":
        at = 0
        for f in t.fields:
            fp = f.packing or packing
            if f.name == arg[0]:
                lo, hi = _register_span(f.type, rest, fp)
                return at + lo, at + hi
            at += register_count(f.type, fp)
        return whole
    if isinstance(t, NumericType) and kind == "m":
        reg = (arg[0] if packing == "row_major" else arg[1]) if t.is_matrix else 0
        return reg, reg
    return whole


def d3d9_constant_registers(effect: N.Effect, entry: N.Function, pack_matrix: str | None = None) -> dict:
    """name -> (first register, count): the float constant registers (cN) fxc gives `entry`'s uniforms for SM
    1-3. Only used uniforms get registers, up to the last register some read touches (proc.reads follows reads
    through local copies); explicit `register(cN)` first (reserving the whole variable, used or not), then
    the rest by decreasing size, ties in declaration order, each at the first gap it fits; the entry's
    `uniform` parameters after the globals, in order. int, uint and bool uniforms take float registers too."""
    from .reach import reach
    from .reads import read_paths
    pack_matrix = pack_matrix or effect.pack_matrix or "column_major"
    reached = reach(effect, [entry])
    last: dict = {}  # id(variable) -> the last register (from its first) that some read touches
    for v, paths in read_paths(reached.functions).items():
        if v.kind == "global":
            last[id(v)] = max(_register_span(v.type, p, _packing(v, pack_matrix))[1] for p in paths)
    taken: list = []
    out: dict = {}

    def place(name, first, count, reserved=None):
        out[name] = (first, count)
        taken.append((first, first + (count if reserved is None else reserved)))

    def first_fit(count):
        at = 0
        for lo, hi in sorted(taken):
            if at + count <= lo:
                break
            at = max(at, hi)
        return at

    numeric = [g for g in reached.globals if g.is_uniform and register_count(g.type) > 0]
    sizes = {g.name: last[id(g)] + 1 if id(g) in last else register_count(g.type, _packing(g, pack_matrix))
             for g in numeric}
    rest = []
    for g in numeric:
        n = g.register_number("c")
        if n is not None:  # a reservation keeps the whole variable's registers from the others
            place(g.name, n, sizes[g.name], register_count(g.type, _packing(g, pack_matrix)))
        else:
            rest.append(g)
    for g in effect.globals:  # ... even where the entry does not read the variable (it gets no registers)
        n = g.register_number("c")
        if g.is_uniform and n is not None and g not in numeric:
            taken.append((n, n + register_count(g.type, _packing(g, pack_matrix))))
    for g in sorted(rest, key=lambda g: -sizes[g.name]):  # sorted() is stable: ties keep declaration order
        place(g.name, first_fit(sizes[g.name]), sizes[g.name])
    for p in entry.params:
        count = register_count(p.type, _packing(p, pack_matrix))
        if p.is_uniform and count:
            n = p.register_number("c")
            place(p.name, n if n is not None else first_fit(count), count)
    return out


def d3d9_sampler_registers(effect: N.Effect, entry: N.Function) -> dict:
    """name -> sampler register (sN) of `entry`'s samplers for SM 1-3, a sampler array's elements as `name[k]` in
    consecutive registers up to the last one used: explicit `register(sN)` first, the rest by decreasing size
    (the used elements), ties the combined samplers of `texture.Sample(sampler)` pairs first, then in
    declaration order, each at the lowest free registers (vkd3d's sampler tests show fxc's order)."""
    from ..ir.types import ArrayType, SamplerType
    from .reach import elements_read, reach
    reached = reach(effect, [entry])
    used = [g for g in reached.globals if isinstance(g.type, SamplerType)
            or (isinstance(g.type, ArrayType) and isinstance(g.type.elem, SamplerType))]
    sizes = {id(g): max(elements_read(g, reached.functions) or {(g.type.size or 1) - 1}) + 1
             if isinstance(g.type, ArrayType) else 1 for g in used}
    used = [g for g in used if g.synthetic] + [g for g in used if not g.synthetic]
    taken: set = set()
    out: dict = {}

    def place(g, first):
        names = [g.name] if isinstance(g.type, SamplerType) else [f"{g.name}[{k}]" for k in range(sizes[id(g)])]
        for k, name in enumerate(names):
            out[name] = first + k
            taken.add(first + k)

    for g in used:
        if g.register_number("s") is not None:
            place(g, g.register_number("s"))
    for g in sorted((g for g in used if g.register_number("s") is None), key=lambda g: -sizes[id(g)]):
        first = 0
        while any(first + k in taken for k in range(sizes[id(g)])):
            first += 1
        place(g, first)
    return out


def d3d9_sampler_allocation(effect: N.Effect, entry: N.Function) -> dict:
    """name -> (first sampler register, count) of `entry`'s samplers for SM 1-3: d3d9_sampler_registers with a
    sampler array's elements taken together (element k is at sN+k)."""
    out: dict = {}
    for name, number in d3d9_sampler_registers(effect, entry).items():
        base = name.split("[")[0]
        first, count = out.get(base, (number, 0))
        out[base] = (first, count + 1)
    return out


def _add_d3d9_registers(effect: N.Effect, uniforms: list, samplers: list) -> None:
    """Each uniform's and sampler's `d3d9_registers`: per shader entry that uses it (every pass's shaders, or the
    stage entries of a file without techniques) {"entry", "register" ("c4", "s0"), "count"} as fxc allocates."""
    from .entries import stage_entries
    shaders = [b.function for t in effect.techniques for p in t.passes
               for b in (p.vertex_shader, p.pixel_shader) if b is not None]
    if not effect.techniques:
        shaders = [f for f, _stage in stage_entries(effect)]
    constants, sampler_regs = {}, {}
    for fn in dict.fromkeys(shaders):
        for name, (first, count) in d3d9_constant_registers(effect, fn).items():
            constants.setdefault(name, []).append({"entry": fn.name, "register": f"c{first}", "count": count})
        for name, (number, count) in d3d9_sampler_allocation(effect, fn).items():
            sampler_regs.setdefault(name, []).append({"entry": fn.name, "register": f"s{number}", "count": count})
    for rec in uniforms:  # (a sampler array is listed among them)
        rec["d3d9_registers"] = constants.get(rec["name"]) or sampler_regs.get(rec["name"], [])
    for rec in samplers:
        rec["d3d9_registers"] = sampler_regs.get(rec["name"], [])


def format_text(d: dict) -> str:
    out = [f"effect {d['file']}"]

    def fmt(v):
        return v if isinstance(v, str) else json.dumps(v)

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
            for stage, ff in p.get("fixed_function", {}).items():
                out.append(f"    {stage} stage: fixed function ({ff['cause']}); the application supplies "
                           + ", ".join(ff["outputs"]))
                for group, states in ff["states"].items():
                    out.append(f"      {group}: " + ", ".join(states))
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
