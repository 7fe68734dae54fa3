"""Declarations in generated NumPy code: types as dtypes and descriptors, zero values, struct classes, globals.

A value of HLSL type T is an array of shape (components..., lanes) (`comp_shape`), a struct an `_rt.Struct`
subclass, an array a Python list; runtime descriptors (`desc`) tell `_rt.zero`, `_rt.copy` and the uniform
converters which.
"""
from __future__ import annotations

from ...ir.types import ArrayType, NumericType, SamplerType, StructType, TextureType
from ...proc.constfold import static_value
from ...proc.reach import sampler_dim


def rank(t) -> int:
    """0 for a scalar, 1 for a vector, 2 for a matrix (and 0 for anything not numeric)."""
    if isinstance(t, NumericType):
        return 2 if t.is_matrix else 1 if t.is_vector else 0
    return 0


def comp_shape(t) -> tuple:
    """The component axes of a numeric type: () for a scalar, (cols,) for a vector, (rows, cols) for a matrix."""
    if t.is_matrix:
        return (t.rows, t.cols)
    if t.is_vector:
        return (t.cols,)
    return ()


class ModuleDecls:
    """The NumpyGenerator's declarations: dtypes, descriptors, zero values, struct classes and the lines that give
    every global, uniform and sampler its value at the top of `_run`."""

    def np_dtype(self, base):
        """Array dtype of a scalar base. int and uint are floats holding whole numbers: SM 2/3 hardware has no
        integer registers, so their values round and overflow as floats do (docs/numpy.md)."""
        if base == "bool":
            return "np.bool_"
        return "_dt"

    def desc(self, t):
        """The runtime descriptor of a type: ('n', shape, dtype), a struct class, or ('a', size, element)."""
        if isinstance(t, NumericType):
            return f"('n', {comp_shape(t)!r}, {self.np_dtype(t.base)})"
        if isinstance(t, StructType):
            return self.struct_name(t)
        if isinstance(t, ArrayType):
            return f"('a', {t.size}, {self.desc(t.elem)})"
        return "None"

    def uniform_desc(self, t):
        """As `desc`, but a uniform array of numbers is one ndarray ('u', size, shape, dtype)."""
        if isinstance(t, ArrayType) and isinstance(t.elem, NumericType):
            return f"('u', {t.size}, {comp_shape(t.elem)!r}, {self.np_dtype(t.elem.base)})"
        return self.desc(t)

    def struct_name(self, st):
        return self.global_name(st, st.name)

    def zero(self, t):
        """Code of a zero value of type `t` (numeric zeros are hoisted constants that broadcast over lanes)."""
        if isinstance(t, NumericType):
            if not comp_shape(t):
                return {"bool": "False", "int": "0", "uint": "0"}.get(t.base, "0.0")
            return self.const(f"np.zeros({comp_shape(t) + (1,)!r}, {self.np_dtype(t.base)})")
        if isinstance(t, StructType):
            return f"{self.struct_name(t)}()"
        if isinstance(t, ArrayType):
            return f"_rt.zero({self.desc(t)})"
        return "None"

    def struct_class_lines(self):
        """A `_rt.Struct` subclass per struct the entry reaches."""
        lines = []
        for st in self.reach.structs:
            fields = ", ".join(repr(self.namer.member(f.name)) for f in st.fields)
            descs = ", ".join(self.desc(f.type) for f in st.fields)
            lines.append(f"class {self.struct_name(st)}(_rt.Struct):")
            lines.append(f"    \"\"\"struct {st.name}\"\"\"")
            lines.append(f"    __slots__ = _fields = ({fields}{',' if len(st.fields) == 1 else ''})")
            lines.append(f"    _descs = ({descs}{',' if len(st.fields) == 1 else ''})")
            if any(self.namer.member(f.name) != f.name for f in st.fields):  # a field renamed for Python (`dir`)
                names = ", ".join(repr(f.name) for f in st.fields)
                lines.append(f"    _hlsl_names = ({names}{',' if len(st.fields) == 1 else ''})")
            lines.append("")
        return lines

    def global_lines(self, writer, ind):
        """Uniforms and globals, in declaration order (initializers may read earlier globals: preshaders). A
        non-constant initializer runs once every global has its value or a zero, also in declaration order, so
        a function it calls may read globals declared after it (as when GLSL runs them at the top of main).
        `writer` is the function writer of the initializer expressions."""
        lines = []
        computed = []  # lines of the non-constant initializers
        for g in self.reach.globals:
            name = self.namer.names[id(g)]
            if isinstance(g.type, TextureType):
                continue
            if isinstance(g.type, SamplerType):
                lines.append(f"{ind}{name} = {self.sampler_binding(g)}")
                continue
            if isinstance(g.type, ArrayType) and isinstance(g.type.elem, SamplerType):
                elems = ", ".join(self.sampler_binding(g, i) for i in range(g.type.size))
                lines.append(f"{ind}{name} = [{elems}]")
                continue
            d = self.uniform_desc(g.type) if g.is_uniform else self.desc(g.type)
            later = g.init is not None and static_value(g.init) is None
            if later:
                init = writer.expr_value(g.init)
                if isinstance(g.type, NumericType):
                    init = f"_rt.convert_static({init}, {d}, {g.name!r})"
                at = ind
                if g.is_uniform:  # a preshader: computed unless the caller passes it
                    computed.append(f"{ind}if {g.name!r} not in _U:")
                    at = ind + "    "
                writer.flush_into(computed, at)
                computed.append(f"{at}{name} = {init}")
            if g.is_uniform:
                default = self.uniform_default(g, d, later, writer, lines, ind)
                lines.append(f"{ind}{name} = _rt.uniform(_U, {g.name!r}, {d}) if {g.name!r} in _U else {default}")
            elif g.init is not None and not later:
                init = writer.expr_value(g.init)
                writer.flush_into(lines, ind)
                if isinstance(g.type, NumericType):
                    init = f"_rt.convert_static({init}, {d}, {g.name!r})"
                lines.append(f"{ind}{name} = {init}")
            else:
                lines.append(f"{ind}{name} = {self.zero(g.type)}")
        return lines + computed

    def uniform_default(self, g, d, later, writer, lines, ind):
        """A uniform's value when the caller does not pass it: its constant initializer, a zero until its
        computed initializer runs, or an error naming it."""
        if g.init is not None and not later:
            init = writer.expr_value(g.init)
            writer.flush_into(lines, ind)
            return f"_rt.convert_static({init}, {d}, {g.name!r})"
        if later:
            return self.zero(g.type)
        if id(g) in self.bound_only:
            return f"_rt.unset({g.name!r})"
        return f"_rt.missing_uniform({g.name!r}, {self.uniform_about(g)!r})"

    def uniform_about(self, v) -> str:
        """What a missing-uniform error says a uniform takes: `float3: shape (3,), float32`."""
        t = v.type
        if isinstance(t, NumericType):
            dt = "bool" if t.base == "bool" else self.dtype
            return f"{t}: shape {comp_shape(t)}, {dt}"
        if isinstance(t, ArrayType) and isinstance(t.elem, NumericType):
            return f"{t}: shape {(t.size,) + comp_shape(t.elem)}, {self.dtype}"
        if isinstance(t, StructType):
            return f"struct {t.name}: a dict by field name ({', '.join(f.name for f in t.fields)})"
        return str(t)

    def sampler_binding(self, g, element=None):
        """A sampler's value: (texture, sampler state, dimension). `g` is a sampler global or an entry's
        `uniform sampler` parameter (no states: D3D9's defaults); `element`: of a sampler array, its element,
        named `g[element]` (its texture is textures["g[element]"])."""
        tex_name = g.texture.name if g.texture is not None else None
        key = g.name if element is None else f"{g.name}[{element}]"
        names = (key, tex_name, *self.sampler_aliases.get(id(g), ())) if element is None else (key,)
        states = {}
        for s in g.states:
            if isinstance(s.value, (str, int, float, bool, tuple)) and s.key != "texture":
                states[s.name] = s.value
        states = self.sampler_states.get(key, states)
        ss = self.const(f"_rt.sampler_state({states!r})")
        dim = sampler_dim(g, self.reach.functions, element)  # a generic sampler: its lookups' dimension
        optional = ", optional=True" if element is not None else ""
        return f"(_rt.texture(_T, {names!r}, {dim!r}{optional}), {ss}, {dim!r})"
