"""Nodes of the typed effect model: expressions (each with its HLSL type), statements, declarations, techniques.

Backends and lint rules read only these nodes. Every node has a `span` into the original source; every name
is resolved to its declaration; implicit conversions are explicit `Convert` nodes.

Traversal: `children(node)` and `walk(node)` (pre-order, no recursion) are the one way to go over the nodes;
there is no visitor class. The consumers want different things from a node kind: the generators a value in
their context (GLSL text with its precedence, NumPy code under the current lane mask), lint and the analyses
a read-only scan. So each generator dispatches on the node's class name by one convention, methods
`stmt_<Node>` / `expr_<Node>` (and `intrinsic_<name>`), and everything that only reads uses `walk`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from ..diagnostics import Diagnostic, Span
from .types import StructField, StructType, Type

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing, which costs start-up time
if TYPE_CHECKING:
    from typing import Any, Literal

    # The values of the model's `kind`-like fields.
    Stage = Literal["vertex", "pixel"]
    VariableKind = Literal["global", "local", "param"]
    Direction = Literal["in", "out", "inout"]
    ConvertKind = Literal["splat", "truncate", "base", "cast"]
    UnaryOp = Literal["-", "+", "!", "~"]
    BinaryOp = Literal["+", "-", "*", "/", "%", "<", ">", "<=", ">=", "==", "!=", "&&", "||", "&", "|", "^",
                       "<<", ">>", ","]
    AssignOp = Literal["=", "+=", "-=", "*=", "/=", "%=", "&=", "|=", "^=", "<<=", ">>="]
    StepOp = Literal["++", "--"]
    PackMatrix = Literal["column_major", "row_major"]


# --------------------------------------------------------------------------- semantics, annotations, states
@dataclass(frozen=True, slots=True)
class Semantic:
    """A normalised semantic: upper-case name and explicit index (`COLOR` = `COLOR0`). `raw` is as written."""
    name: str
    index: int = 0
    raw: str = ""

    def __str__(self) -> str:
        return f"{self.name}{self.index}"


@dataclass(slots=True, eq=False)
class Annotation:
    type: Type
    name: str
    value: Any  # Python value: str, bool, int, float, or tuple of numbers
    span: Span


@dataclass(slots=True, eq=False)
class ShaderBinding:
    """`compile <profile> entry(args)` in a pass: `args` bind to the entry's `uniform` parameters in order."""
    stage: Stage
    profile: str
    function: Function
    args: list[Expr]  # already converted to the bound parameters' types
    span: Span


@dataclass(slots=True, eq=False)
class AsmShader:
    """`asm { ... }` or a shader-assembly file: kept so that the pass using it can be diagnosed."""
    stage: str | None
    span: Span


@dataclass(slots=True, eq=False)
class ShaderChoice:
    """`VertexShader = (vsArray[CurNumBones]);`: one of an array's shaders, chosen by an index expression at
    build time (the index variable's initial value, or a value the caller sets)."""
    stage: str
    array: "Variable"
    index: "Expr"
    choices: list  # list[ShaderBinding | AsmShader | None], the array's elements
    span: Span
    chosen: Any = None  # the element selected (proc.select.select_choice): initial values, or values set
    value: int | None = None  # the index value that selected it (None: not known at build time)
    chosen_by: str = ""  # "initial value" (of the index variable), "constant" (the index expression), or "set"


@dataclass(slots=True, eq=False)
class StateAssignment:
    """A render or sampler state: `name` as written, `key` lower-cased; `value` is a Python value
    (str for enum-like identifiers, bool, int, float, tuple), a Variable (texture reference),
    a ShaderBinding, or None for NULL."""
    name: str
    index: int | None
    value: Any
    span: Span
    expr: Expr | None = None  # the typed expression, when the value was an expression

    @property
    def key(self) -> str:
        return self.name.lower()


# --------------------------------------------------------------------------- declarations
@dataclass(slots=True, frozen=True)
class Register:
    """One `register(...)` clause: `stage` is the profile or stage it is for ("vs", "ps_3_0") or None for
    every stage; `cls` the register class (c, b, i or s) and `number` its index."""
    stage: str | None
    cls: str
    number: int


@dataclass(slots=True, eq=False)
class Variable:
    """A global, static global, local, or parameter. `kind` is "global" | "local" | "param"."""
    name: str
    type: Type
    kind: VariableKind
    span: Span
    storage: frozenset[str] = frozenset()  # "static", "uniform", "extern", "shared", "const", "row_major", ...
    semantic: Semantic | None = None
    register: str | None = None  # as written, brackets folded: "c4", "vs_3_0,c4"; clauses space-separated
    registers: list[Register] = field(default_factory=list)
    annotations: list[Annotation] = field(default_factory=list)
    init: Expr | None = None
    direction: Direction = "in"  # parameters
    states: list[StateAssignment] = field(default_factory=list)  # samplers
    texture: Variable | None = None  # samplers: the bound texture variable
    shaders: list = field(default_factory=list)  # VertexShader/PixelShader globals: their compiled shaders
    interpolation: tuple[str, ...] = ()
    synthetic: bool = False  # a temporary the front end made (switch flags, flattened casts), not a declaration

    @property
    def is_uniform(self) -> bool:
        """A value the application sets (a global that is not `static`, or a `uniform` parameter)."""
        if self.kind == "global":
            return "static" not in self.storage
        return self.kind == "param" and "uniform" in self.storage

    @property
    def is_const(self) -> bool:
        return "const" in self.storage

    def register_number(self, letter: str) -> int | None:
        """N of an explicit `register(<letter>N)` (`register(ps_3_0, s2)` included; of several clauses the
        last), else None."""
        return next((r.number for r in reversed(self.registers) if r.cls == letter), None)

    def __repr__(self) -> str:
        return f"Variable({self.name}: {self.type}, {self.kind})"


@dataclass(slots=True, eq=False)
class Function:
    name: str
    return_type: Type
    params: list[Variable]
    span: Span
    return_semantic: Semantic | None = None
    body: Block | None = None  # None for a forward declaration without definition
    storage: frozenset[str] = frozenset()
    locals: list[Variable] = field(default_factory=list)  # every local declared in the body
    legacy_refusals: list = field(default_factory=list)  # (code, message, span) SM 1-3 profiles refuse in the body

    @property
    def signature(self) -> str:
        return f"{self.return_type} {self.name}({', '.join(str(p.type) for p in self.params)})"

    def __repr__(self) -> str:
        return f"Function({self.signature})"


@dataclass(slots=True, eq=False)
class Typedef:
    name: str
    type: Type
    span: Span


@dataclass(slots=True, eq=False)
class Pass:
    name: str
    annotations: list[Annotation]
    states: list[StateAssignment]  # shader bindings included
    span: Span
    vertex_shader: ShaderBinding | None = None
    pixel_shader: ShaderBinding | None = None
    choices: dict = field(default_factory=dict)  # stage -> ShaderChoice, where a shader array is indexed
    asm: dict = field(default_factory=dict)  # stage -> AsmShader, where the pass uses shader assembly


@dataclass(slots=True, eq=False)
class Technique:
    name: str
    annotations: list[Annotation]
    passes: list[Pass]
    span: Span


@dataclass(slots=True, eq=False)
class Effect:
    """One effect file after preprocessing, parsing, lowering and type checking."""
    filename: str
    globals: list[Variable]  # in declaration order (uniforms, statics, textures, samplers)
    structs: list[StructType]
    functions: list[Function]  # definitions and overloads, in order
    techniques: list[Technique]
    typedefs: list[Typedef] = field(default_factory=list)
    pack_matrix: PackMatrix = "column_major"  # from #pragma pack_matrix
    warnings: list[Diagnostic] = field(default_factory=list)
    errors: list[Diagnostic] = field(default_factory=list)  # only when loaded with recover=True (lint)
    lost_words: set[str] = field(default_factory=set)  # identifiers in declarations lost to syntax errors (lint)
    files: dict[str, str] = field(default_factory=dict)  # file name -> original text (for diagnostics)
    source: Any = None  # front.preprocess.Preprocessed

    def function(self, name: str) -> Function | None:
        """The (first) defined function of that name."""
        for f in self.functions:
            if f.name == name and f.body is not None:
                return f
        for f in self.functions:
            if f.name == name:
                return f
        return None

    def overloads(self, name: str) -> list:
        return [f for f in self.functions if f.name == name]

    def global_(self, name: str) -> Variable | None:
        for g in self.globals:
            if g.name == name:
                return g
        return None

    def technique(self, name: str) -> Technique | None:
        for t in self.techniques:
            if t.name == name:
                return t
        return None

    @property
    def uniforms(self) -> list:
        return [g for g in self.globals if g.is_uniform]


# --------------------------------------------------------------------------- expressions
@dataclass(slots=True, eq=False)
class Expr:
    type: Type
    span: Span


@dataclass(slots=True, eq=False)
class Literal(Expr):
    value: Any  # bool | int | float


@dataclass(slots=True, eq=False)
class Invalid(Expr):
    """An expression that has an error (type ERROR; only in lint mode's models): `parts` are its operands that
    did lower, kept so that usage rules still see what they read."""
    parts: list[Expr]


@dataclass(slots=True, eq=False)
class VarRef(Expr):
    var: Variable


@dataclass(slots=True, eq=False)
class Swizzle(Expr):
    """Vector (or scalar) swizzle; `indices` are component numbers 0..3 (`.zyx` = (2, 1, 0))."""
    base: Expr
    indices: tuple[int, ...]
    text: str = ""


@dataclass(slots=True, eq=False)
class MatrixSwizzle(Expr):
    """`M._m01_m10` / `M._12`: `elements` are zero-based (row, col) pairs."""
    base: Expr
    elements: tuple[tuple[int, int], ...]
    text: str = ""


@dataclass(slots=True, eq=False)
class Member(Expr):
    base: Expr
    field: StructField

    @property
    def name(self) -> str:
        return self.field.name


@dataclass(slots=True, eq=False)
class Index(Expr):
    """Array element, vector component, or matrix row."""
    base: Expr
    index: Expr


@dataclass(slots=True, eq=False)
class Unary(Expr):
    op: UnaryOp
    operand: Expr


@dataclass(slots=True, eq=False)
class Binary(Expr):
    """Operands already converted to a common type (comparison results are bool)."""
    op: BinaryOp
    left: Expr
    right: Expr


@dataclass(slots=True, eq=False)
class Ternary(Expr):
    """`c ? a : b`; component-wise when `cond` is a bool vector."""
    cond: Expr
    then: Expr
    otherwise: Expr


@dataclass(slots=True, eq=False)
class Assign(Expr):
    """`target op value`, op in = += -= *= /= %= &= |= ^= <<= >>=. For `=` the value is converted to the target
    type; for a compound op it has the operation's type in the target's shape, whose base can differ
    (`i += 0.5` on an int computes in float and converts the result back, as HLSL does)."""
    op: AssignOp
    target: Expr
    value: Expr


@dataclass(slots=True, eq=False)
class IncDec(Expr):
    op: StepOp
    target: Expr
    prefix: bool


@dataclass(slots=True, eq=False)
class Call(Expr):
    """A call of a user function; arguments converted to the parameter types (out/inout are l-values)."""
    function: Function
    args: list[Expr]


@dataclass(slots=True, eq=False)
class IntrinsicCall(Expr):
    """A call of an HLSL intrinsic; `name` is the HLSL name (`mul`, `tex2Dlod`...), args converted."""
    name: str
    args: list[Expr]


@dataclass(slots=True, eq=False)
class Construct(Expr):
    """`float4(v.xyz, 1)`: components in order; each arg is a numeric expression of the result's base type."""
    args: list[Expr]


@dataclass(slots=True, eq=False)
class Convert(Expr):
    """A type conversion. kind: "splat" (scalar to vector/matrix), "truncate" (drop trailing components or
    matrix rows/cols), "base" (int/float/bool/half change, same shape), "cast" (an explicit C cast that is
    none of those, e.g. struct from scalar). `explicit` is True for C casts written in the source."""
    expr: Expr
    kind: ConvertKind
    explicit: bool = False


@dataclass(slots=True, eq=False)
class InitList(Expr):
    """`{a, b, c}` initializer, flattened into the target type's components or array elements."""
    elems: list[Expr]


# --------------------------------------------------------------------------- statements
@dataclass(slots=True, eq=False)
class Stmt:
    span: Span


@dataclass(slots=True, eq=False)
class Block(Stmt):
    stmts: list[Stmt]


@dataclass(slots=True, eq=False)
class DeclStmt(Stmt):
    vars: list[Variable]  # each with an optional .init


@dataclass(slots=True, eq=False)
class ExprStmt(Stmt):
    expr: Expr


@dataclass(slots=True, eq=False)
class If(Stmt):
    cond: Expr  # bool scalar
    then: Stmt
    otherwise: Stmt | None
    attributes: tuple[str, ...] = ()  # [unroll], [loop], [branch]...: lower-case names


@dataclass(slots=True, eq=False)
class For(Stmt):
    init: Stmt | None
    cond: Expr | None
    step: Expr | None
    body: Stmt
    attributes: tuple[str, ...] = ()  # [unroll], [loop], [branch]...: lower-case names


@dataclass(slots=True, eq=False)
class While(Stmt):
    cond: Expr
    body: Stmt
    attributes: tuple[str, ...] = ()  # [unroll], [loop], [branch]...: lower-case names


@dataclass(slots=True, eq=False)
class DoWhile(Stmt):
    body: Stmt
    cond: Expr
    attributes: tuple[str, ...] = ()  # [unroll], [loop], [branch]...: lower-case names


@dataclass(slots=True, eq=False)
class Break(Stmt):
    pass


@dataclass(slots=True, eq=False)
class Continue(Stmt):
    in_looped_switch: bool = False  # inside a switch that a loop holds (SM 1-3 profiles refuse it)


@dataclass(slots=True, eq=False)
class Return(Stmt):
    value: Expr | None
    in_looped_switch: bool = False  # inside a switch that a loop holds (SM 1-3 profiles refuse it)


@dataclass(slots=True, eq=False)
class Discard(Stmt):
    pass


# --------------------------------------------------------------------------- traversal
def children(node) -> list:
    """Direct child nodes (expressions and statements) of a model node, in source order."""
    t = type(node)
    fn = _CHILDREN.get(t)
    return fn(node) if fn else []


_CHILDREN = {
    Swizzle: lambda n: [n.base], MatrixSwizzle: lambda n: [n.base], Member: lambda n: [n.base],
    Index: lambda n: [n.base, n.index], Unary: lambda n: [n.operand], Binary: lambda n: [n.left, n.right],
    Ternary: lambda n: [n.cond, n.then, n.otherwise], Assign: lambda n: [n.target, n.value],
    IncDec: lambda n: [n.target], Call: lambda n: list(n.args), IntrinsicCall: lambda n: list(n.args),
    Construct: lambda n: list(n.args), Convert: lambda n: [n.expr], InitList: lambda n: list(n.elems),
    Invalid: lambda n: list(n.parts), Block: lambda n: list(n.stmts),
    DeclStmt: lambda n: [v.init for v in n.vars if v.init is not None],
    ExprStmt: lambda n: [n.expr],
    If: lambda n: [n.cond, n.then] + ([n.otherwise] if n.otherwise else []),
    For: lambda n: [x for x in (n.init, n.cond, n.step, n.body) if x is not None],
    While: lambda n: [n.cond, n.body], DoWhile: lambda n: [n.body, n.cond],
    Return: lambda n: [n.value] if n.value is not None else [],
}


# The same children, last first and as tuples, for the walkers' stacks (no list to build and reverse per node);
# kinds without children are absent.
_CHILDREN_LAST_FIRST = {
    Swizzle: lambda n: (n.base,), MatrixSwizzle: lambda n: (n.base,), Member: lambda n: (n.base,),
    Index: lambda n: (n.index, n.base), Unary: lambda n: (n.operand,), Binary: lambda n: (n.right, n.left),
    Ternary: lambda n: (n.otherwise, n.then, n.cond), Assign: lambda n: (n.value, n.target),
    IncDec: lambda n: (n.target,), Call: lambda n: n.args[::-1], IntrinsicCall: lambda n: n.args[::-1],
    Construct: lambda n: n.args[::-1], Convert: lambda n: (n.expr,), InitList: lambda n: n.elems[::-1],
    Invalid: lambda n: n.parts[::-1], Block: lambda n: n.stmts[::-1],
    DeclStmt: lambda n: [v.init for v in reversed(n.vars) if v.init is not None],
    ExprStmt: lambda n: (n.expr,),
    If: lambda n: (n.then, n.cond) if n.otherwise is None else (n.otherwise, n.then, n.cond),
    For: lambda n: [x for x in (n.body, n.step, n.cond, n.init) if x is not None],
    While: lambda n: (n.body, n.cond), DoWhile: lambda n: (n.cond, n.body),
    Return: lambda n: (n.value,) if n.value is not None else (),
}


def walk(node):
    """Every node below and including `node`, pre-order, without recursion (deep inputs are safe)."""
    stack = [node]
    pop, push, last_first = stack.pop, stack.extend, _CHILDREN_LAST_FIRST.get
    while stack:
        n = pop()
        yield n
        f = last_first(type(n))
        if f is not None:
            push(f(n))


def walk_list(node, kinds=None) -> list:
    """`list(walk(node))`, built without a generator (for the analyses that keep a body's nodes); with `kinds`
    (a set of node classes), only the nodes of those kinds, in the same order."""
    out, stack = [], [node]
    pop, push, add, last_first = stack.pop, stack.extend, out.append, _CHILDREN_LAST_FIRST.get
    while stack:
        n = pop()
        t = type(n)
        if kinds is None or t in kinds:
            add(n)
        f = last_first(t)
        if f is not None:
            push(f(n))
    return out


def has_effects(e) -> bool:
    """An assignment, increment or user call inside `e`: its text may not be repeated or dropped."""
    return any(isinstance(n, (Assign, IncDec, Call)) for n in walk(e))


def lvalue_var(e) -> Variable | None:
    """The variable an l-value (a swizzle, member or index chain: `a.b[i].xy`) writes, or None."""
    while isinstance(e, (Swizzle, MatrixSwizzle, Member, Index)):
        e = e.base
    return e.var if isinstance(e, VarRef) else None


def changes_state(e, _seen=None) -> bool:
    """Whether evaluating `e` changes what outlives it (so it may not be skipped): an assignment or increment, or a
    call of a user function that writes a global, has an out or inout parameter, discards, or calls one that does.
    A call of a function that only computes (`eon_albedo(mu, r)`) does not."""
    seen = set() if _seen is None else _seen
    for n in walk(e):
        if isinstance(n, (Assign, IncDec)) or isinstance(n, IntrinsicCall) and n.name == "clip":
            return True
        if isinstance(n, Call) and id(n.function) not in seen:
            seen.add(id(n.function))
            fn = n.function
            if fn.body is None or any(p.direction != "in" for p in fn.params) or _body_changes_state(fn, seen):
                return True
    return False


def _body_changes_state(fn: Function, seen: set) -> bool:
    # a static local keeps its value from call to call: writing it is a change too
    own = {id(v) for v in fn.params} | {id(v) for v in fn.locals if "static" not in v.storage}
    for n in walk(fn.body):
        if isinstance(n, Discard) or isinstance(n, IntrinsicCall) and n.name == "clip":
            return True
        if isinstance(n, (Assign, IncDec)):
            var = lvalue_var(n.target)
            if var is None or id(var) not in own:  # (an l-value of another form: assume the worst)
                return True
        if isinstance(n, Call) and changes_state(n, seen):
            return True
    return False
