"""Backend identifier naming: HLSL names are kept unless the target reserves them, else renamed deterministically.

One algorithm for every target; what differs is the target's table (`RULES`): its reserved words, the prefixes
kept for generated names, and whether every name must be distinct. GLSL overloads functions and scopes locals,
so an HLSL name keeps one GLSL name everywhere (and a new name must not capture any HLSL identifier). The NumPy
module puts globals and functions into one Python scope, so there every name the namer hands out is distinct
(each function gets a child scope for its locals).
"""
from __future__ import annotations

import builtins
import keyword
from dataclasses import dataclass


@dataclass(frozen=True)
class Rules:
    """What a target reserves and how new names are formed."""
    target: str
    words: frozenset  # keywords and predefined names a user name may not take
    prefixes: tuple  # prefixes of generated names (and the target's own): a user name with one is renamed
    escape: str  # put in front of such a name ("gl_tint" -> "hgl_tint")
    infix: str | None  # a substring the target reserves ("__" in GLSL); collapsed in new names
    unique: bool  # every name handed out is distinct within a scope


# Keywords and reserved words of GLSL 1.10 / GLSL ES 1.00 (reserved words are errors in every version).
_GLSL_BASE = """attribute const uniform varying break continue do for while if else in out inout float int void bool
true false lowp mediump highp precision invariant discard return mat2 mat3 mat4 vec2 vec3 vec4 ivec2 ivec3 ivec4
bvec2 bvec3 bvec4 sampler1D sampler2D sampler3D samplerCube sampler1DShadow sampler2DShadow struct asm class union
enum typedef template this packed goto switch default inline noinline volatile public static extern external
interface long short double half fixed unsigned input output hvec2 hvec3 hvec4 dvec2 dvec3 dvec4 fvec2 fvec3 fvec4
sampler2DRect sampler3DRect sampler2DRectShadow sizeof cast namespace using superp main""".split()
# Added (as keywords or reserved) by GLSL 1.20 and 1.30+ / ES 3.00; reserved everywhere to keep names stable.
_GLSL_LATER = """mat2x2 mat2x3 mat2x4 mat3x2 mat3x3 mat3x4 mat4x2 mat4x3 mat4x4 centroid flat smooth noperspective
uint uvec2 uvec3 uvec4 case isampler1D isampler2D isampler3D isamplerCube usampler1D usampler2D usampler3D
usamplerCube sampler1DArray sampler2DArray isampler2DArray usampler2DArray samplerCubeShadow sampler2DArrayShadow
layout patch sample subroutine common partition active filter image1D image2D image3D imageCube resource
coherent restrict readonly writeonly buffer shared atomic_uint precise samplerBuffer isamplerBuffer usamplerBuffer
sampler2DMS isampler2DMS usampler2DMS dmat2 dmat3 dmat4 iimage2D uimage2D""".split()
# Built-in functions of any target: a user name equal to one would hide the built-in.
_GLSL_FUNCTIONS = """radians degrees sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh pow exp log exp2 log2
sqrt inversesqrt abs sign floor trunc round roundEven ceil fract mod modf min max clamp mix step smoothstep isnan
isinf floatBitsToInt floatBitsToUint intBitsToFloat uintBitsToFloat fma frexp ldexp length distance dot cross
normalize ftransform faceforward reflect refract matrixCompMult outerProduct transpose determinant inverse
lessThan lessThanEqual greaterThan greaterThanEqual equal notEqual any all not texture textureProj textureLod
textureOffset textureGrad textureSize texelFetch texture1D texture2D texture3D textureCube texture1DProj
texture2DProj texture3DProj texture1DLod texture2DLod texture3DLod textureCubeLod texture2DProjLod shadow2D
shadow1D dFdx dFdy fwidth noise1 noise2 noise3 noise4 emit EmitVertex EndPrimitive barrier packHalf2x16
unpackHalf2x16""".split()

# Every GLSL target uses the union, so that a name means the same GLSL identifier on all targets.
_GLSL_WORDS = frozenset(_GLSL_BASE) | frozenset(_GLSL_LATER) | frozenset(_GLSL_FUNCTIONS)
_PYTHON_WORDS = frozenset(set(keyword.kwlist) | set(getattr(keyword, "softkwlist", [])) | set(dir(builtins))
                          | {"np", "self", "shader", "run", "inputs", "uniforms", "textures"})

RULES = {
    # GLSL: keywords, reserved words and built-in functions of every target (a name means the same identifier
    # on all targets); gl_ is the implementation's, fx_/a_/v_/o_ are the generator's helpers and interface.
    "glsl": Rules("glsl", _GLSL_WORDS, ("gl_", "fx_", "a_", "v_", "o_"), "h", "__", unique=False),
    # Python: keywords, soft keywords, builtins and the generated module's own names; generated names start with _.
    "numpy": Rules("numpy", _PYTHON_WORDS, ("_",), "u", None, unique=True),
}


def identifiers(effect) -> set:
    """Every HLSL identifier of an effect (globals, structs and fields, functions, parameters, locals)."""
    out = set()
    for g in effect.globals:
        out.add(g.name)
    for s in effect.structs:
        out.add(s.name)
        out.update(f.name for f in s.fields)
    for f in effect.functions:
        out.add(f.name)
        out.update(p.name for p in f.params)
        out.update(v.name for v in f.locals)
    return out


class Namer:
    """Names of model objects (by identity) in a target's output; `renamed` maps HLSL names to changed ones."""

    def __init__(self, target: str, taken=(), parent: "Namer | None" = None):
        self.rules = RULES[target]
        self.taken = set(taken)  # names a new name must not take
        self.parent = parent
        self.names: dict = {}  # id(obj) -> name
        self.renamed: dict = {}  # hlsl name -> new name (reflection)

    def scope(self) -> "Namer":
        """A child scope (a function's locals): sees the names given here, hands out names distinct from them."""
        return Namer(self.rules.target, self.taken, self)

    def legal(self, name: str) -> bool:
        r = self.rules
        return not (name in r.words or name.startswith(r.prefixes) or (r.infix and r.infix in name))

    def _stem(self, name: str) -> str:
        r = self.rules
        if name.startswith(r.prefixes):
            name = r.escape + name
        if r.infix:
            while r.infix in name:
                name = name.replace(r.infix, r.infix[0])
            name = name.strip(r.infix[0]) or "x"
        return name

    def fresh(self, name: str) -> str:
        """A name for `name` that is legal on the target and (where new) clashes with nothing taken."""
        r = self.rules
        if self.legal(name) and not (r.unique and name in self.taken):
            if r.unique:
                self.taken.add(name)
            return name
        if not r.unique and name in self.renamed:
            return self.renamed[name]
        c = self.numbered(name)
        if not r.unique:
            self.renamed[name] = c
        return c

    def numbered(self, name: str, plain: bool = True) -> str:
        """A new name from `name` (made legal on the target first): the legal stem itself when `plain`, else or
        if taken `stem_1`, `stem_2`...; the first that clashes with nothing taken, which is taken from now on."""
        stem = name if self.legal(name) else self._stem(name)
        cands = ([stem] if self.legal(stem) else [stem + "_"]) if plain else []
        cands += [f"{stem}_{i}" for i in range(1, 10000)]
        for c in cands:
            if self.legal(c) and c not in self.taken:
                self.taken.add(c)
                return c
        raise AssertionError(name)  # pragma: no cover

    def member(self, name: str) -> str:
        """A name in its own namespace (a Python attribute): only made legal, never numbered."""
        if self.legal(name):
            return name
        stem = self._stem(name)
        return stem if self.legal(stem) else stem + "_"

    def get(self, obj):
        """The name already given to `obj` here or in an enclosing scope, else None."""
        n = self.names.get(id(obj))
        if n is None and self.parent is not None:
            return self.parent.get(obj)
        return n

    def of(self, obj, name: str) -> str:
        """The name of `obj` (given on first use, from its HLSL name)."""
        n = self.get(obj)
        if n is None:
            n = self.names[id(obj)] = self.fresh(name)
        return n
