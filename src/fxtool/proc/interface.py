"""An entry point's interface: parameters and return value flattened into semantic slots, and its uniform parameters.

The one flattener used by both backends, lint's stage linkage and bench. Struct types are flattened field by field
(nested structs too); the semantic of a leaf is the field's, parameter's or return value's, with its meaning at
this stage applied (`SV_Position` read by a pixel shader is VPOS). What to do with a slot that has no semantic, or a
type a consumer cannot pass, is the consumer's decision (`require=` makes a missing semantic an error).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

from ..diagnostics import UNKNOWN_SPAN, Span, error
from ..ir import nodes as N
from ..ir.semantics import stage_semantic
from ..ir.types import ArrayType, NumericType, StructType, Type


@dataclass
class MatrixPart:
    """Which register of a matrix input a slot is: D3D9 feeds a floatRxC in C registers of R components, register
    k holding column k (column_major, the default), or in R registers of C components holding the rows
    (row_major). `element`: which matrix of an array of matrices (`float4x4 m[2] : BLENDWEIGHT0`)."""
    matrix: NumericType
    index: int
    packing: str  # "column_major" | "row_major"
    element: int | None = None


@dataclass
class Slot:
    """One leaf of an entry point's interface: a parameter, a struct field, or the return value."""
    sem: N.Semantic | None  # stage meaning applied; None when the declaration has no semantic
    type: Type
    span: Span
    param: N.Variable | None = None  # the parameter it belongs to; None for the return value
    fields: tuple = ()  # the struct fields from the parameter's (or return value's) type down to this leaf
    part: MatrixPart | None = None  # set on the registers of a matrix input (d3d9_registers)

    @property
    def semantic(self) -> str | None:
        """`TEXCOORD0`."""
        return str(self.sem) if self.sem is not None else None

    @property
    def name(self) -> str | None:
        """The semantic's name without index (`TEXCOORD`)."""
        return self.sem.name if self.sem is not None else None

    @property
    def index(self) -> int:
        return self.sem.index if self.sem is not None else 0

    @property
    def path(self) -> str:
        """`input.normal_world`, `return value.pos_clip`."""
        root = self.param.name if self.param is not None else "return value"
        return ".".join([root] + [f.name for f in self.fields])

    @property
    def what(self) -> str:
        """How a diagnostic names the declaration: `field 'uv'`, `parameter 'pos'`, `the return value`."""
        if self.fields:
            return f"field '{self.fields[-1].name}'"
        return f"parameter '{self.param.name}'" if self.param is not None else "the return value"


@dataclass
class Interface:
    """Inputs (in/inout parameters) and outputs (out/inout parameters in order, then the return value) as slots,
    and the uniform parameters with the compile arguments a pass binds to them (None: unbound, `param.init` is
    the default)."""
    function: N.Function
    stage: str
    inputs: list
    outputs: list
    uniforms: list  # [(parameter, the expression the pass binds to it, or None)]


def _flatten(t: Type, sem, stage: str, direction: str, span: Span, param, fields: tuple, out: list):
    if isinstance(t, StructType):
        for f in t.fields:
            _flatten(f.type, f.semantic, stage, direction, f.span or span, param, fields + (f,), out)
        return
    out.append(Slot(stage_semantic(sem, stage, direction) if sem is not None else None, t, span, param, fields))


def interface(fn: N.Function, stage: str, args=(), require: str | None = None) -> Interface:
    """The interface of `fn` as a `stage` ("vertex" | "pixel") entry; `args` are the expressions a pass binds to
    its uniform parameters in order. With `require` (a diagnostic code) a slot without a semantic is an error."""
    ins, outs, uniforms = [], [], []
    for p in fn.params:
        if "uniform" in p.storage:
            i = len(uniforms)
            uniforms.append((p, args[i] if i < len(args) else None))
            continue
        if p.direction in ("in", "inout"):
            _flatten(p.type, p.semantic, stage, "in", p.span, p, (), ins)
        if p.direction in ("out", "inout"):
            _flatten(p.type, p.semantic, stage, "out", p.span, p, (), outs)
    if fn.return_type.hlsl != "void":
        _flatten(fn.return_type, fn.return_semantic, stage, "out", fn.span, None, (), outs)
    if require is not None:
        for s in ins + outs:
            if s.sem is None:
                raise error(require, f"{s.what} of the {stage} shader entry needs a semantic", s.span or UNKNOWN_SPAN)
    return Interface(fn, stage, ins, outs, uniforms)


def of_binding(binding: N.ShaderBinding, require: str | None = None) -> Interface:
    """The interface of a pass's shader: its entry at its stage, with the compile arguments bound."""
    return interface(binding.function, binding.stage, binding.args, require)


def d3d9_registers(slots: list, pack_matrix: str = "column_major", matrices: bool = False) -> list:
    """The slots as D3D9 registers, with consecutive semantic indices as a D3D9 vertex declaration numbers them:
    an array of vectors (`float2 uv[5] : TEXCOORD1`) one slot per element; with `matrices`, a matrix
    (`float4x4 m : BLENDWEIGHT`) one per register (MatrixPart says which), packed as the parameter's
    row_major/column_major says, else as `pack_matrix` (a struct field's packing is the effect's), and an array
    of matrices (`float4x4 m[2] : BLENDWEIGHT0`) its elements' registers in order (BLENDWEIGHT0..7)."""
    out = []
    for s in slots:
        t = s.type
        if isinstance(t, ArrayType) and isinstance(t.elem, NumericType) and not t.elem.is_matrix and t.size:
            out += array_elements(s, pack_matrix)
        elif matrices and isinstance(t, ArrayType) and isinstance(t.elem, NumericType) and t.size and s.sem:
            for k, e in enumerate(array_elements(s, pack_matrix)):
                out += [replace(r, part=replace(r.part, element=k)) for r in d3d9_registers([e], pack_matrix, True)]
        elif matrices and isinstance(t, NumericType) and t.is_matrix and s.sem is not None:
            packing = matrix_packing(s, pack_matrix)
            count, size = (t.rows, t.cols) if packing == "row_major" else (t.cols, t.rows)
            out += [replace(s, sem=N.Semantic(s.sem.name, s.sem.index + k), type=NumericType(t.base, 0, size),
                            part=MatrixPart(t, k, packing)) for k in range(count)]
        else:
            out.append(s)
    return out


def matrix_packing(s: Slot, pack_matrix: str) -> str:
    """How a matrix slot's registers hold it: the parameter's row_major/column_major, else `pack_matrix`."""
    storage = s.param.storage if s.param is not None and not s.fields else ()
    return next((p for p in ("row_major", "column_major") if p in storage), pack_matrix)


def array_elements(s: Slot, pack_matrix: str) -> list:
    """The elements of an array slot of vectors or matrices as slots of their own, on consecutive D3D9 registers:
    element k of `float2 uv[5] : TEXCOORD1` is TEXCOORD(1 + k), of `float4x4 m[2] : BLENDWEIGHT0` (column_major:
    four registers each) BLENDWEIGHT(4k)."""
    t = s.type
    step = 1
    if t.elem.is_matrix:
        step = t.elem.rows if matrix_packing(s, pack_matrix) == "row_major" else t.elem.cols
    return [replace(s, sem=N.Semantic(s.sem.name, s.sem.index + k * step), type=t.elem) for k in range(t.size)]
