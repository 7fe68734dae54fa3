"""GLSL statements: a `stmt_<Node>` method per statement kind, and initializers as statements need them."""
from __future__ import annotations

from ...diagnostics import Span, error
from ...ir import nodes as N
from ...ir.types import ArrayType, NumericType, StructType, Type
from ...codes import G_STAGE
from .arrays import leaf_count, leaf_type
from .decls import has_array
from .exprs import P_ASSIGN, P_POST, P_REL


class StmtsMixin:
    """GlslStageWriter's statements."""

    def stmt(self, s: N.Stmt):
        m = getattr(self, "stmt_" + type(s).__name__)
        m(s)

    def stmt_Block(self, s: N.Block):
        self.emit("{")
        self.indent += 1
        for x in s.stmts:
            self.stmt(x)
        self.indent -= 1
        self.emit("}")

    def sub(self, s: N.Stmt):
        """A statement as the body of if/for/while: always braced."""
        if isinstance(s, N.Block):
            self.stmt_Block(s)
        else:
            self.emit("{")
            self.indent += 1
            self.stmt(s)
            self.indent -= 1
            self.emit("}")

    def stmt_DeclStmt(self, s: N.DeclStmt):
        for v in s.vars:
            name = self.namer.of(v, v.name)
            if v.init is None:
                self.emit(self.decl(v.type, name, v.span) + ";")
            elif isinstance(v.type, ArrayType) and not self.target.array_constructors:
                self.emit(self.decl(v.type, name, v.span) + ";")
                self.assign_init(name, v.init, v.type, v.span)
            else:
                self.emit(f"{self.decl(v.type, name, v.span)} = {self.init_text(v.init, v.type, v.span)};")

    def assign_init(self, name: str, init: N.Expr, t: Type, span: Span):
        if (isinstance(t, ArrayType) or has_array(t) and isinstance(init, N.InitList)) \
                and not self.target.array_constructors:
            if isinstance(init, N.VarRef) and isinstance(t.elem, ArrayType):  # flat arrays: leaf by leaf
                for i in range(leaf_count(t)):
                    self.emit(f"{name}[{i}] = {self.expr(init, P_POST)}[{i}];")
                return
            if isinstance(init, N.VarRef):  # a copy (a written uniform's, W0004): element by element
                for i in range(t.size):
                    index = N.Literal(NumericType("int"), span, i)
                    self.assign_init(f"{name}[{i}]", N.Index(t.elem, span, init, index), t.elem, span)
                return
            if not isinstance(init, N.InitList):
                raise self.unsupported("an array assignment", span)
            for path, text in self.flat_init(t, iter(init.elems), name, span):
                self.emit(f"{path} = {text};")
        else:
            self.emit(f"{name} = {self.init_text(init, t, span)};")

    def flat_init(self, t: Type, it, path: str, span: Span):
        """(place, value text) assignments that fill `path` of type `t` from the initializer leaves `it`, without
        an array constructor (GLSL 110, ES 100): element by element, and field by field where a field holds one."""
        if isinstance(t, ArrayType):  # an array of arrays is one flat array (back/glsl/arrays.py)
            for i in range(leaf_count(t)):
                yield from self.flat_init(leaf_type(t), it, f"{path}[{i}]", span)
        elif isinstance(t, StructType) and has_array(t):
            for f in t.fields:
                yield from self.flat_init(f.type, it, f"{path}.{self.namer.of(f, f.name)}", span)
        else:
            yield path, self.group(t, it, span)

    def init_text(self, init: N.Expr, t: Type, span: Span) -> str:
        if isinstance(init, N.InitList):
            return self.group(t, iter(init.elems), span)
        return self.expr(init)

    def group(self, t: Type, it, span: Span) -> str:
        """Regroup flattened initializer leaves into GLSL constructors of type `t`."""
        if isinstance(t, ArrayType):
            if not self.target.array_constructors:
                raise self.unsupported("an array constructor", span)
            elems = [self.group(leaf_type(t), it, span) for _ in range(leaf_count(t))]  # flat: arrays.py
            return f"{self.type_decl(t, span)}({', '.join(elems)})"
        if isinstance(t, StructType):
            return f"{self.gtype(t, span)}({', '.join(self.group(f.type, it, span) for f in t.fields)})"
        if isinstance(t, NumericType):
            parts = [self.expr(next(it)) for _ in range(t.components)]
            if t.is_scalar:
                return parts[0]
            if self.emulated(t):
                return self.build_matrix(t, [(p, 1, None) for p in parts], span)
            return f"{self.gtype(t, span)}({', '.join(parts)})"
        raise self.unsupported(f"an initializer of type '{t}'", span)

    def stmt_ExprStmt(self, s: N.ExprStmt):
        e = s.expr
        if isinstance(e, N.IntrinsicCall) and e.name == "clip":
            self.clip(e)
            return
        if isinstance(e, N.IntrinsicCall) and e.name == "sincos":
            x = self.expr(e.args[0], P_POST)
            self.emit(f"{self.expr(e.args[1], P_ASSIGN + 1)} = sin({x});")
            self.emit(f"{self.expr(e.args[2], P_ASSIGN + 1)} = cos({x});")
            return
        self.emit(self.expr(e) + ";")

    def clip(self, e: N.IntrinsicCall):
        if self.stage != "pixel":
            raise error(G_STAGE, "clip() is only valid in a pixel shader", e.span)
        a = e.args[0]
        if a.type.is_scalar:
            self.emit(f"if ({self.expr(a, P_REL + 1)} < 0.0) discard;")
        else:
            self.emit(f"if (any(lessThan({self.expr(a)}, {self.gtype(a.type, a.span)}(0.0)))) discard;")

    def stmt_If(self, s: N.If):
        self.emit(f"if ({self.expr(s.cond)})")
        self.sub(s.then)
        o = s.otherwise
        while o is not None:
            if isinstance(o, N.If):
                self.emit(f"else if ({self.expr(o.cond)})")
                self.sub(o.then)
                o = o.otherwise
            else:
                self.emit("else")
                self.sub(o)
                o = None

    def stmt_For(self, s: N.For):
        init = ""
        if isinstance(s.init, N.DeclStmt):
            parts = []
            for v in s.init.vars:
                name = self.namer.of(v, v.name)
                parts.append(name + (f" = {self.init_text(v.init, v.type, v.span)}" if v.init is not None else ""))
            init = f"{self.gtype(s.init.vars[0].type, s.span)} {', '.join(parts)}" if parts else ""
        elif isinstance(s.init, N.ExprStmt):
            init = self.expr(s.init.expr)
        cond = self.expr(s.cond) if s.cond is not None else ""
        step = self.expr(s.step) if s.step is not None else ""
        self.emit(f"for ({init}; {cond}; {step})".replace("; )", ";)"))
        self.sub(s.body)

    def stmt_While(self, s: N.While):
        self.emit(f"while ({self.expr(s.cond)})")
        self.sub(s.body)

    def stmt_DoWhile(self, s: N.DoWhile):
        self.emit("do")
        self.sub(s.body)
        self.emit(f"while ({self.expr(s.cond)});")

    def stmt_Break(self, s):
        self.emit("break;")

    def stmt_Continue(self, s):
        self.emit("continue;")

    def stmt_Return(self, s: N.Return):
        self.emit(f"return {self.expr(s.value)};" if s.value is not None else "return;")

    def stmt_Discard(self, s):
        if self.stage != "pixel":
            raise error(G_STAGE, "discard is only valid in a pixel shader", s.span)
        self.emit("discard;")
