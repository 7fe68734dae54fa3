"""GLSL types and declarations: type names, sampler types, struct, uniform and global declarations."""
from __future__ import annotations

from ...diagnostics import Span
from ...ir import nodes as N
from ...ir.types import ArrayType, NumericType, SamplerType, StructType, TextureType, Type, leaf_types
from ...proc.constfold import static_value
from ...proc.reach import elements_read, sampler_dim
from . import matrices as M
from .arrays import leaf_count, leaf_type


def column_shape(t: Type):
    """(rows, cols, array size or None) of a non-square matrix or a one-dimensional array of them."""
    n = None
    if isinstance(t, ArrayType) and isinstance(t.elem, NumericType):
        n, t = t.size, t.elem
    if isinstance(t, NumericType) and t.is_matrix and t.rows != t.cols and t.is_float:
        return t.rows, t.cols, n
    return None


def has_array(t: Type) -> bool:
    """An array, or a struct holding one at any depth (targets without array constructors fill it in pieces)."""
    if isinstance(t, ArrayType):
        return True
    return isinstance(t, StructType) and any(has_array(f.type) for f in t.fields)


def is_preshader(g: N.Variable) -> bool:
    """A non-static global whose initializer is not a constant: D3DX evaluated it on the CPU from other uniforms."""
    return g.is_uniform and g.init is not None and static_value(g.init) is None


def uniform_columns(effect: N.Effect, used: set, target) -> dict:
    """The uniforms kept as columns (back/glsl/matrices.py): on a target without matCxR, each non-square uniform
    matrix the pass uses, id(global) -> (rows, cols, array size or None)."""
    columns = {}
    for g in effect.globals:
        if id(g) in used and g.is_uniform and not is_preshader(g):
            shape = column_shape(g.type)
            if shape is not None and (not target.non_square or 1 in shape[:2]):  # GLSL has no mat4x1
                columns[id(g)] = shape
    return columns


def is_sampler_array(t: Type) -> bool:
    """An array of samplers (`sampler samB[2]`, of arrays too): each element is bound to a unit of its own."""
    return isinstance(t, ArrayType) and isinstance(leaf_type(t), SamplerType)


def sampler_units(effect: N.Effect, used: set, functions) -> dict:
    """Sampler units, id(global) -> [unit of each element] (one for a plain sampler): each sampler the pass uses,
    shared by both stages; a sampler array's elements up to the last one `functions` read (all of them where an
    index is not constant) in consecutive units, as D3D9 allocates its sampler registers
    (proc/reflect.py d3d9_sampler_registers). An explicit register(sN) starts at unit N, the others take the
    lowest free units in declaration order."""
    samplers = [g for g in effect.globals if id(g) in used
                and (isinstance(g.type, SamplerType) or is_sampler_array(g.type))]
    counts = {id(g): 1 if isinstance(g.type, SamplerType) else leaf_count(g.type) for g in samplers}
    for g in samplers:
        if is_sampler_array(g.type) and isinstance(g.type.elem, SamplerType):  # of arrays: all (arrays.py)
            counts[id(g)] = max(elements_read(g, functions) or {counts[id(g)] - 1}) + 1
    units: dict = {}
    for g in samplers:
        if g.register_number("s") is not None:
            units[id(g)] = [g.register_number("s") + k for k in range(counts[id(g)])]
    taken = {u for us in units.values() for u in us}
    for g in samplers:
        if id(g) not in units:
            first = 0
            while any(first + k in taken for k in range(counts[id(g)])):
                first += 1
            units[id(g)] = [first + k for k in range(counts[id(g)])]
            taken.update(units[id(g)])
    return units


def split_sampler_arrays(effect: N.Effect, units: dict, functions, namer) -> dict:
    """The sampler arrays whose elements are looked up in different dimensions (tex2D(sam[0]), tex1D(sam[1]): fxc
    allows it below SM 4), id(global) -> the GLSL name of each element bound: a GLSL array has one sampler type, so
    each element is a uniform of its own (`sam_1`), read at constant indices."""
    out = {}
    for g in effect.globals:
        if id(g) in units and is_sampler_array(g.type) and isinstance(g.type.elem, SamplerType):
            count = len(units[id(g)])
            if len({sampler_dim(g, functions, k) for k in range(count)}) > 1:
                base = namer.of(g, g.name)
                out[id(g)] = [namer.numbered(f"{base}_{k}") for k in range(count)]
    return out


def matrix_upload(g: N.Variable, t: NumericType, columns: dict, pack_matrix: str) -> dict:
    """How a matrix uniform is uploaded here (its layout: `columns`, the uniforms kept as columns), and the D3D9
    constant registers it takes (for comparison; `pack_matrix`: the effect's default packing)."""
    count = g.type.size if isinstance(g.type, ArrayType) else 1
    packing = next((p for p in ("row_major", "column_major") if p in g.storage), pack_matrix)
    out = {"d3d9_registers": (t.rows if packing == "row_major" else t.cols) * count, "d3d9_packing": packing}
    if id(g) in columns:
        out["layout"] = "columns"
        out["type"] = f"{M.vec(t.rows)}[{t.cols * count}]"
        out["vectors"] = t.cols * count
        out["upload_as"] = (f"{t.cols * count} {M.vec(t.rows)}: for each matrix k, its column j "
                            f"(M[0][j] .. M[{t.rows - 1}][j]) at element {t.cols}*k+j")
    else:
        out["layout"] = "rows"
        out["vectors"] = t.rows * count  # GLSL column i = HLSL row i: one vector location each
    return out


class DeclsMixin:
    """GlslStageWriter's types and declarations."""

    def gtype(self, t: Type, span: Span, check: bool = True) -> str:
        if isinstance(t, NumericType):
            base = t.base
            if t.is_matrix:
                if base not in ("float", "half", "double") and check:
                    raise self.unsupported(f"the {base} matrix type '{t}'", span)
                if self.emulated(t) or t.rows == t.cols == 1:
                    return M.mat(M.side(t.rows, t.cols))  # padded; 1x1 a float (back/glsl/matrices.py)
                return f"mat{t.rows}" if t.rows == t.cols else f"mat{t.rows}x{t.cols}"
            if base in ("half", "double", "int", "uint"):
                base = "float"  # SM 2/3 integers are floats (module docstring)
            prefix = {"float": "vec", "int": "ivec", "uint": "uvec", "bool": "bvec"}[base]
            return base if t.is_scalar else f"{prefix}{t.cols}"
        if isinstance(t, StructType):
            return self.namer.of(t, t.name)
        if isinstance(t, SamplerType):
            if t.dim == "1D" and not self.target.texture_1d:
                return "sampler2D"  # GLSL ES has no 1D textures: a 1D texture is bound as an N x 1 2D texture
            return {"1D": "sampler1D", "2D": "sampler2D", "3D": "sampler3D", "CUBE": "samplerCube"}[t.dim]
        if isinstance(t, ArrayType):
            return self.gtype(t.elem, span, check)
        raise self.unsupported(f"the type '{t}'", span)

    def type_decl(self, t: Type, span: Span, check: bool = True) -> str:
        """GLSL type with array suffix as used in reflection (`mat4x3[26]`); an array of arrays flat
        (back/glsl/arrays.py: `float[2][3]` is `float[6]`)."""
        dims = f"[{leaf_count(t)}]" if isinstance(t, ArrayType) else ""
        return self.gtype(leaf_type(t), span, check) + dims

    def decl(self, t: Type, name: str, span: Span) -> str:
        n = t
        while isinstance(n, ArrayType):
            if n.size == 0:
                raise self.unsupported("an unsized array", span)
            n = n.elem
        dims = f"[{leaf_count(t)}]" if isinstance(t, ArrayType) else ""
        return f"{self.gtype(leaf_type(t), span)} {name}{dims}"

    def sampler_type(self, g: N.Variable, element: int | None = None) -> str:
        """The GLSL sampler type of a sampler global (of each element of a sampler array; of its `element` where
        the array is split, split_sampler_arrays)."""
        functions = [f for r in (self.gen.reach_vs, self.gen.reach_ps) if r for f in r.functions]
        if element is not None:
            return self.gtype(SamplerType("sampler" + sampler_dim(g, functions, element)), g.span)
        if isinstance(g.type, ArrayType):
            declared = leaf_type(g.type)
            dims = (sampler_dim(g, functions, k) for k in range(g.type.size or 0)) \
                if isinstance(g.type.elem, SamplerType) else ()
            return self.gtype(SamplerType("sampler" + next((d for d in dims if d != declared.dim), declared.dim)),
                              g.span)  # GLSL's elements share one type: that of the first lookup
        dim = sampler_dim(g, functions)  # a generic sampler takes the dimension of its lookups
        if g.type.kind == "sampler" and dim == g.type.dim:  # ... or of those through an entry parameter bound to it
            bound = [p for iface in (self.gen.vs_iface, self.gen.ps_iface) if iface for p, arg in iface.uniforms
                     if isinstance(arg, N.VarRef) and arg.var is g and isinstance(p.type, SamplerType)]
            dim = next((d for d in (sampler_dim(p, functions) for p in bound) if d != g.type.dim), dim)
        return self.gtype(SamplerType("sampler" + dim), g.span)

    def declarations(self, r) -> tuple:
        """The stage's structs (in dependency order) and globals (uniforms, samplers, statics, preshader values)
        that `r` (its reach) uses, as GLSL lines; and the (global, name) whose initializers run in main()."""
        gen = self.gen
        decls: list = []
        for s in r.structs:
            fields = "".join(f"    {self.decl(f.type, self.namer.of(f, f.name), f.span or s.span)};\n"
                             for f in s.fields)
            decls.append(f"struct {self.gtype(s, s.span)} {{\n{fields}}};")
        init_in_main = []
        for g in r.globals:
            if isinstance(g.type, TextureType) or g.type.hlsl == "string":
                continue
            name = self.namer.of(g, g.name)
            if isinstance(g.type, SamplerType):
                decls.append(f"uniform {self.sampler_type(g)} {name};  // unit {gen.units[id(g)][0]}")
                continue
            if id(g) in gen.split_samplers:  # a sampler array of mixed dimensions: a uniform per element
                for k, (element, unit) in enumerate(zip(gen.split_samplers[id(g)], gen.units[id(g)])):
                    decls.append(f"uniform {self.sampler_type(g, k)} {element};  // unit {unit}: {g.name}[{k}]")
                continue
            if id(g) in gen.units:  # a sampler array
                units = ", ".join(map(str, gen.units[id(g)]))
                decls.append(f"uniform {self.sampler_type(g)} {name}[{leaf_count(g.type)}];  // units {units}")
                continue
            if id(g) in gen.columns:
                rows, cols, n = gen.columns[id(g)]
                decls.append(f"uniform {M.vec(rows)} {name}[{cols * (n or 1)}];  // {g.type}: {cols} columns per "
                             "matrix")
                continue
            if g.is_uniform and not is_preshader(g):
                text = f"uniform {self.decl(g.type, name, g.span)}"
                if g.init is not None and self.target.uniform_initializers and not isinstance(g.type, StructType):
                    text += " = " + self.init_text(g.init, g.type, g.span)
                decls.append(text + ";")
                continue
            # static globals and preshader values: a constant initializer stays, anything else runs in main()
            init = g.init if g.init is not None or g.is_uniform else _zeros(g.type, g.span)
            is_const = static_value(init) is not None
            if init is not None and is_const and (self.target.array_constructors or not has_array(g.type)):
                qual = "const " if g.is_const or ("static" in g.storage and g.is_const) else ""
                decls.append(f"{qual}{self.decl(g.type, name, g.span)} = {self.init_text(init, g.type, g.span)};")
            else:
                what = "preshader value, computed in main()" if g.is_uniform else "static global"
                decls.append(f"{self.decl(g.type, name, g.span)};  // {what}")
                if init is not None:
                    init_in_main.append((g, name, init))
        return decls, init_in_main


def _zeros(t: Type, span: Span) -> N.InitList | None:
    """The value a static global without initializer has in D3D9, zero in every component, as an initializer
    (GLSL leaves an uninitialized global undefined); None for one that holds a texture or sampler."""
    leaves = list(leaf_types(t))
    if not all(isinstance(lt, NumericType) for lt in leaves):
        return None
    zero = {"bool": False, "int": 0, "uint": 0}
    return N.InitList(t, span, [N.Literal(lt, span, zero.get(lt.base, 0.0)) for lt in leaves])
