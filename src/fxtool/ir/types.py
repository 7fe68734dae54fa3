"""HLSL types of the typed effect model: scalars, vectors, matrices, arrays, structs, samplers, textures."""
from __future__ import annotations

from dataclasses import dataclass, field

# Scalar bases ordered by HLSL's promotion rank (binary operators convert to the higher rank).
SCALAR_BASES = ("bool", "int", "uint", "half", "float", "double")
RANK = {b: i for i, b in enumerate(SCALAR_BASES)}
FLOAT_BASES = ("half", "float", "double")
# Aliases that behave as float for every purpose of this tool.
BASE_ALIASES = {"fixed": "half", "min16float": "half", "min10float": "half", "min16int": "int",
                "min12int": "int", "min16uint": "uint", "dword": "uint"}

SAMPLER_KINDS = ("sampler", "sampler1D", "sampler2D", "sampler3D", "samplerCUBE")
TEXTURE_KINDS = ("texture", "texture1D", "texture2D", "texture3D", "textureCUBE", "Texture",
                 "Texture1D", "Texture2D", "Texture3D", "TextureCube")


class Type:
    __slots__ = ()

    @property
    def hlsl(self) -> str:  # pragma: no cover - overridden
        raise NotImplementedError

    def __str__(self) -> str:
        return self.hlsl


@dataclass(frozen=True, slots=True)
class NumericType(Type):
    """Scalar (rows = cols = 0), vector (rows = 0, cols = n), or matrix (rows x cols)."""
    base: str
    rows: int = 0
    cols: int = 0
    # "vector" / "matrix" for a scalar written `float1` / `float1x1`: typed as a scalar everywhere (equal to it),
    # but fxc's intrinsics and indexing refuse some of those (one_component_error)
    spelled: str = field(default="", compare=False)

    @property
    def is_scalar(self) -> bool:
        return self.cols == 0

    @property
    def is_vector(self) -> bool:
        return self.rows == 0 and self.cols > 0

    @property
    def is_matrix(self) -> bool:
        return self.rows > 0

    @property
    def size(self) -> int:
        """Vector length (1 for scalars)."""
        return self.cols or 1

    @property
    def components(self) -> int:
        return (self.rows or 1) * (self.cols or 1)

    @property
    def is_float(self) -> bool:
        return self.base in FLOAT_BASES

    @property
    def hlsl(self) -> str:
        if self.is_matrix:
            return f"{self.base}{self.rows}x{self.cols}"
        if self.is_vector:
            return f"{self.base}{self.cols}"
        return self.base

    def with_base(self, base: str) -> "NumericType":
        return NumericType(base, self.rows, self.cols)

    def row_type(self) -> "NumericType":
        return NumericType(self.base, 0, self.cols)


@dataclass(frozen=True, slots=True)
class ArrayType(Type):
    elem: Type
    size: int  # 0 when unsized

    @property
    def hlsl(self) -> str:
        return f"{self.elem.hlsl}[{self.size or ''}]"


@dataclass(slots=True, eq=False)
class StructField:
    name: str
    type: Type
    semantic: object | None  # ir.nodes.Semantic
    span: "object"
    interpolation: tuple = ()
    packing: str | None = None  # row_major/column_major, by modifier or #pragma pack_matrix; None: the variable's


@dataclass(slots=True, eq=False)
class StructType(Type):
    name: str
    fields: list = field(default_factory=list)  # list[StructField]
    span: "object" = None

    @property
    def hlsl(self) -> str:
        return self.name

    def field(self, name: str) -> StructField | None:
        for f in self.fields:
            if f.name == name:
                return f
        return None

    def __hash__(self):
        return id(self)


@dataclass(frozen=True, slots=True)
class SamplerType(Type):
    kind: str  # one of SAMPLER_KINDS

    @property
    def dim(self) -> str:
        dims = {"sampler": "2D", "sampler1D": "1D", "sampler2D": "2D", "sampler3D": "3D", "samplerCUBE": "CUBE"}
        return dims[self.kind]

    @property
    def hlsl(self) -> str:
        return self.kind


@dataclass(frozen=True, slots=True)
class TextureType(Type):
    kind: str

    @property
    def hlsl(self) -> str:
        return self.kind


@dataclass(frozen=True, slots=True)
class SimpleType(Type):
    """void, string, and the effect-only object types (vertexshader, pixelshader)."""
    name: str

    @property
    def hlsl(self) -> str:
        return self.name


VOID = SimpleType("void")
STRING = SimpleType("string")
SHADER = SimpleType("shader")
ERROR = SimpleType("<error>")  # an expression that already has a diagnostic (lint mode lowers past errors)


def scalar(base: str) -> NumericType:
    return NumericType(base)


def vector(base: str, n: int) -> NumericType:
    return NumericType(base, 0, n) if n > 1 else NumericType(base)


def matrix(base: str, rows: int, cols: int) -> NumericType:
    return NumericType(base, rows, cols)


BOOL, INT, UINT, HALF, FLOAT, DOUBLE = (scalar(b) for b in SCALAR_BASES)
FLOAT2, FLOAT3, FLOAT4 = vector("float", 2), vector("float", 3), vector("float", 4)
FLOAT4X4 = matrix("float", 4, 4)


def parse_builtin(name: str) -> Type | None:
    """The type named by a builtin HLSL type keyword (`float3`, `half4x4`, `sampler2D`...), or None."""
    t = _BUILTIN_CACHE.get(name)
    if t is not None or name in _BUILTIN_CACHE:
        return t
    t = _parse_builtin(name)
    _BUILTIN_CACHE[name] = t
    return t


_BUILTIN_CACHE: dict = {}


def _parse_builtin(name: str) -> Type | None:
    if name == "void":
        return VOID
    if name == "string":
        return STRING
    # fxc reads `vector` and `matrix` in any case (`Vector`, `maTrix`: vkd3d's suite), and `DWORD` as `dword`
    if name.lower() == "vector":
        return FLOAT4
    if name.lower() == "matrix":
        return FLOAT4X4
    if name == "DWORD":
        return scalar("uint")
    if name in ("vertexshader", "pixelshader", "VertexShader", "PixelShader"):
        return SHADER
    if name in SAMPLER_KINDS:
        return SamplerType(name)
    if name in TEXTURE_KINDS:
        return TextureType(name)
    # fxc takes the DX9 sampler and texture keywords in any case (SAMPLER2D, TEXTURECUBE)
    low = name.lower()
    for kind in SAMPLER_KINDS:
        if kind.lower() == low:
            return SamplerType(kind)
    for kind in TEXTURE_KINDS:
        if kind.lower() == low:
            return TextureType(kind)
    for base in SCALAR_BASES + tuple(BASE_ALIASES):
        if name.startswith(base):
            rest = name[len(base):]
            real = BASE_ALIASES.get(base, base)
            if rest == "":
                return scalar(real)
            if rest == "1":
                return NumericType(real, spelled="vector")  # float1 behaves as a scalar
            if len(rest) == 1 and rest in "234":
                return vector(real, int(rest))
            if rest == "1x1":
                return NumericType(real, spelled="matrix")  # float1x1 behaves as a scalar, like float1
            if len(rest) == 3 and rest[0] in "1234" and rest[1] == "x" and rest[2] in "1234":
                return matrix(real, int(rest[0]), int(rest[2]))
    return None


def is_numeric(t: Type) -> bool:
    return isinstance(t, NumericType)


def promote(a: str, b: str) -> str:
    return a if RANK[a] >= RANK[b] else b


def struct_of(t: Type) -> StructType | None:
    """The struct a type is, or holds arrays of (`S[4]` -> S); None for every other type."""
    while isinstance(t, ArrayType):
        t = t.elem
    return t if isinstance(t, StructType) else None


def leaf_types(t: Type):
    """The scalar (or non-numeric) leaves of `t`, in flattened order (an unsized array counts one element)."""
    if isinstance(t, ArrayType):
        for _ in range(max(t.size, 1)):
            yield from leaf_types(t.elem)
    elif isinstance(t, StructType):
        for f in t.fields:
            yield from leaf_types(f.type)
    elif isinstance(t, NumericType):
        for _ in range(t.components):
            yield NumericType(t.base)
    else:
        yield t
