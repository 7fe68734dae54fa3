"""GLSL expressions: `expr_<Node>` methods, operators and precedence, value conversions, non-square values."""
from __future__ import annotations

from ...diagnostics import Span, UNKNOWN_SPAN
from ...ir import nodes as N
from ...ir.types import ArrayType, NumericType, StructType, Type
from ...proc import constfold
from ...proc.constfold import static_value
from . import matrices as M
from .arrays import flat_sum, is_sub_array, leaf_count, leaf_type, scaled

# GLSL operator precedence, loosest first: expr(e, prec) parenthesizes what binds looser than `prec`.
P_COMMA, P_ASSIGN, P_TERN, P_OR, P_XOR, P_AND, P_BOR, P_BXOR, P_BAND, P_EQ, P_REL, P_SHIFT, P_ADD, P_MUL, \
    P_UNARY, P_POST, P_ATOM = range(1, 18)
BIN_PREC = {"||": P_OR, "&&": P_AND, "|": P_BOR, "^": P_BXOR, "&": P_BAND, "==": P_EQ, "!=": P_EQ, "<": P_REL,
            ">": P_REL, "<=": P_REL, ">=": P_REL, "<<": P_SHIFT, ">>": P_SHIFT, "+": P_ADD, "-": P_ADD, "*": P_MUL,
            "/": P_MUL, "%": P_MUL, ",": P_COMMA}
VEC_CMP = {"<": "lessThan", ">": "greaterThan", "<=": "lessThanEqual", ">=": "greaterThanEqual", "==": "equal",
           "!=": "notEqual"}


def float_lit(v: float):
    if v != v:
        return "(0.0 / 0.0)", P_ATOM
    if v in (float("inf"), float("-inf")):
        return ("(1.0 / 0.0)" if v > 0 else "(-1.0 / 0.0)"), P_ATOM
    s = repr(v)
    if "e" in s:
        mant, exp = s.split("e")
        if "." not in mant:
            mant += ".0"
        s = f"{mant}e{exp}"
    elif "." not in s:
        s += ".0"
    return (s, P_ATOM) if v >= 0 and not s.startswith("-") else (s, P_UNARY)


class ExprsMixin:
    """GlslStageWriter's expressions."""

    def expr(self, e: N.Expr, prec: int = P_ASSIGN) -> str:
        text, p = self.expr_passthrough(e)
        return f"({text})" if p < prec else text

    def folded_int(self, e: N.Expr):
        """An int or uint expression's folded value (text, precedence) where float32 evaluation could differ
        (constfold.beyond_float32: fxc folds integer constants exactly, in 32 bits), else None."""
        t = e.type
        if not (isinstance(e, (N.Literal, N.Unary, N.Binary, N.VarRef)) and isinstance(t, NumericType)
                and t.base in ("int", "uint") and not t.is_matrix and constfold.beyond_float32(e, self.gen.known)):
            return None
        v = constfold.const_value(e, self.gen.known)
        if v is None:
            return None
        if not isinstance(v, tuple):
            return float_lit(float(v))
        return f"{self.gtype(t, e.span)}({', '.join(float_lit(float(x))[0] for x in v)})", P_POST

    def expr_passthrough(self, e: N.Expr):
        folded = self.folded_int(e)
        return folded if folded is not None else getattr(self, "expr_" + type(e).__name__)(e)

    def expr_Literal(self, e: N.Literal):
        t = e.type
        v = e.value
        if isinstance(t, NumericType) and t.base == "bool" or isinstance(v, bool):
            return ("true" if v else "false"), P_ATOM
        return float_lit(float(v))

    def expr_VarRef(self, e: N.VarRef):
        bound = self.bound_args.get(id(e.var))
        if bound is not None:  # a sampler parameter of the entry: the sampler the pass binds to it
            return self.expr_passthrough(bound)
        if id(e.var) in self.gen.columns:
            cols = self.column_texts(e)
            if cols is None:
                raise self.unsupported(f"the non-square uniform matrix array '{e.var.name}' used as a whole "
                                       "(index it)", e.span)
            t = e.type
            return f"{self.use(M.load(t.rows, t.cols))}({', '.join(cols)})", P_POST
        return self.namer.of(e.var, e.var.name), P_ATOM

    def expr_Swizzle(self, e: N.Swizzle):
        bt = e.base.type
        if isinstance(bt, NumericType) and bt.is_scalar:
            base = self.expr(e.base)
            if len(e.indices) == 1:
                return self.expr_passthrough(e.base)
            return f"{self.gtype(e.type, e.span)}({base})", P_POST
        return f"{self.expr(e.base, P_POST)}.{''.join('xyzw'[i] for i in e.indices)}", P_POST

    def expr_MatrixSwizzle(self, e: N.MatrixSwizzle):
        cols = self.column_texts(e.base)
        if cols is not None:
            parts = [M.comp(cols[c], r, e.base.type.rows) for r, c in e.elements]
        else:
            base = self.expr(e.base, P_POST)
            n = M.side(e.base.type.rows, e.base.type.cols)
            parts = [M.elem(base, r, c, n) for r, c in e.elements]
        if len(parts) == 1:
            return parts[0], P_POST
        return f"{self.gtype(e.type, e.span)}({', '.join(parts)})", P_POST

    def expr_Member(self, e: N.Member):
        return f"{self.expr(e.base, P_POST)}.{self.namer.of(e.field, e.field.name)}", P_POST

    def index_text(self, index: N.Expr) -> str:
        """An index as a GLSL int (SM 2/3 ints are floats in the GLSL this backend writes)."""
        if isinstance(index, N.Literal) and isinstance(index.value, (int, float)):
            return str(int(index.value))
        return f"int({self.expr(index)})"

    def flat_element(self, e: N.Index):
        """(the flat GLSL array, the terms of the flat index) of `e`, an element or sub-array of an array of
        arrays (back/glsl/arrays.py)."""
        if is_sub_array(e.base):
            root, terms = self.flat_element(e.base)
        else:
            root, terms = self.expr(e.base, P_POST), []
        return root, terms + [scaled(self.index_text(e.index), leaf_count(e.type))]

    def expr_Index(self, e: N.Index):
        bt = e.base.type
        if isinstance(e.base, N.VarRef) and id(e.base.var) in self.gen.split_samplers:
            names = self.gen.split_samplers[id(e.base.var)]  # an element of a split sampler array: its uniform
            k = constfold.const_value(e.index)
            if not isinstance(k, int) or isinstance(k, bool) or not 0 <= k < len(names):
                raise self.unsupported("a sampler array with elements of different dimensions indexed by a "
                                       "non-constant", e.span)
            return names[k], P_POST
        if is_sub_array(e):  # a sub-array as a value: built from its elements
            if not self.target.array_constructors:
                raise self.unsupported("a sub-array of an array of arrays as a value (no array constructors)",
                                       e.span)
            if any(N.has_effects(x.index) for x in N.walk(e) if isinstance(x, N.Index)):
                raise self.unsupported("a sub-array of an array of arrays indexed with side effects", e.span)
            root, terms = self.flat_element(e)
            n = leaf_count(e.type)
            elems = [f"{root}[{flat_sum(terms + [k])}]" for k in range(n)]
            return f"{self.gtype(leaf_type(e.type), e.span)}[{n}]({', '.join(elems)})", P_POST
        if isinstance(bt, NumericType) and not bt.is_matrix and bt.components == 1:  # `m[2][0]` of a float4x1
            return self.expr_passthrough(e.base)
        if is_sub_array(e.base):  # an element of an array of arrays: one index into the flat array
            root, terms = self.flat_element(e)
            return f"{root}[{flat_sum(terms)}]", P_POST
        if self.gen.columns:
            cols = self.column_texts(e)
            if cols is not None:  # an element of a uniform matrix array in the column form, as a value
                return f"{self.use(M.load(e.type.rows, e.type.cols))}({', '.join(cols)})", P_POST
            cols = self.column_texts(e.base) if isinstance(bt, NumericType) and bt.is_matrix else None
            if cols is not None:  # row i of it: component i of every column
                k = static_value(e.index)
                if isinstance(k, (int, float)) and not isinstance(k, bool):
                    parts = [M.comp(c, int(k), bt.rows) for c in cols]
                else:
                    if N.has_effects(e.index):
                        raise self.unsupported("an index with side effects into a non-square uniform matrix",
                                               e.span)
                    parts = [c if bt.rows == 1 else f"{c}[{self.index_text(e.index)}]" for c in cols]
                return f"{M.vec(len(cols))}({', '.join(parts)})", P_POST
        if isinstance(bt, NumericType) and bt.rows == bt.cols == 1:  # row 0 of a 1x1 matrix: the float itself
            return self.expr(e.base, P_POST), P_POST
        text = f"{self.expr(e.base, P_POST)}[{self.index_text(e.index)}]"
        if self.emulated(bt):  # row i of a padded matrix: its first C components
            return M.head(text, bt.cols, M.side(bt.rows, bt.cols)), P_POST
        return text, P_POST

    def expr_Unary(self, e: N.Unary):
        t = e.operand.type
        if e.op == "+":
            return self.expr(e.operand, P_UNARY), P_UNARY
        if e.op == "!" and isinstance(t, NumericType) and not t.is_scalar:
            return f"not({self.expr(e.operand)})", P_POST
        if e.op == "~":
            if not self.target.modern:
                raise self.unsupported("the bitwise operator '~'", e.span)
            return f"{self.gtype(e.type, e.span)}(~{self.itype(t)}({self.expr(e.operand)}))", P_POST
        return f"{e.op}{self.expr(e.operand, P_UNARY)}", P_UNARY

    def operand(self, x: N.Expr, prec: int) -> str:
        """A binary operand; scalar splats stay scalars (GLSL mixes scalars and vectors/matrices in + - * /)."""
        if isinstance(x, N.Convert) and x.kind == "splat" and isinstance(x.expr.type, NumericType) \
                and x.expr.type.base == x.type.base:
            return self.expr(x.expr, prec)
        return self.expr(x, prec)

    def expr_Binary(self, e: N.Binary):
        op = e.op
        if op == ",":  # always parenthesized: in an argument list a bare comma would split the argument
            return f"({self.expr(e.left, P_ASSIGN)}, {self.expr(e.right, P_ASSIGN)})", P_ATOM
        lt = e.left.type
        vec = isinstance(lt, NumericType) and not lt.is_scalar
        if op in VEC_CMP and vec:
            if lt.is_matrix:
                raise self.unsupported("a comparison of matrices", e.span)
            return f"{VEC_CMP[op]}({self.expr(e.left)}, {self.expr(e.right)})", P_POST
        if op in ("&&", "||") and (N.changes_state(e.left) or N.changes_state(e.right)):
            return self.both_operands(e), P_POST
        if op in ("&&", "||") and vec:
            n = lt.cols
            a, b = self.expr(e.left, P_POST), self.expr(e.right, P_POST)
            comps = [f"{a}.{c} {op} {b}.{c}" for c in "xyzw"[:n]]
            return f"bvec{n}({', '.join(comps)})", P_POST
        if op in ("&", "|", "^", "<<", ">>"):
            return self.bitwise(op, e.left, e.right, e.type, e.span), P_POST
        if op == "%":
            return self.modulo(e.left, e.right, e.type, e.span), P_POST
        if op == "/" and isinstance(lt, NumericType) and lt.base in ("int", "uint") and not lt.is_matrix:
            return self.int_division(e.left, e.right, e.type, e.span), P_POST
        if op == "*" and isinstance(lt, NumericType) and lt.is_matrix:
            for a, b in ((e.left, e.right), (e.right, e.left)):
                if isinstance(b, N.Convert) and b.kind == "splat":
                    return f"{self.expr(a, P_MUL)} * {self.expr(b.expr, P_MUL + 1)}", P_MUL
            return f"matrixCompMult({self.expr(e.left)}, {self.expr(e.right)})", P_POST
        p = BIN_PREC[op]
        if op in ("==", "!=", "<", ">", "<=", ">=", "&&", "||"):
            return f"{self.expr(e.left, p)} {op} {self.expr(e.right, p + 1)}", p
        return f"{self.operand(e.left, p)} {op} {self.operand(e.right, p + 1)}", p

    def int_division(self, left: N.Expr, right: N.Expr, t: NumericType, span: Span) -> str:
        """Integer `/` as SM 2/3 runs it (ints are floats there): the float quotient truncated toward zero."""
        return self.truncate(f"{self.operand(left, P_MUL)} / {self.operand(right, P_MUL + 1)}", t)

    def bitwise(self, op: str, left: N.Expr, right: N.Expr, t: NumericType, span: Span) -> str:
        """A bitwise operator (SM 4 integers; the targets before GLSL 1.30 / ES 3.00 have none): computed on the
        GLSL integers of the whole-number floats."""
        if not self.target.modern:
            raise self.unsupported(f"the bitwise operator '{op}'", span)
        a = f"{self.itype(left.type)}({self.expr(left)})"
        b = f"{self.itype(right.type)}({self.expr(right)})"
        if op in ("<<", ">>") and left.type.base != right.type.base:
            b = f"{self.itype(right.type.with_base(left.type.base))}({b})"
        return f"{self.gtype(t, span)}({a} {op} {b})"

    def modulo(self, left: N.Expr, right: N.Expr, t: NumericType, span: Span) -> str:
        if t.is_matrix:
            raise self.unsupported("'%' on matrices", span)
        gt = self.gtype(t, span)
        if t.is_float:
            self.use_helper("fx_fmod", gt)
            return f"fx_fmod({self.expr(left)}, {self.expr(right)})"
        ft = self.gtype(t.with_base("float"), span)
        self.use_helper("fx_fmod", ft)
        return f"{gt}(fx_fmod({ft}({self.expr(left)}), {ft}({self.expr(right)})))"

    def expr_Ternary(self, e: N.Ternary):
        ct = e.cond.type
        if isinstance(e.type, NumericType) and (N.changes_state(e.then) or N.changes_state(e.otherwise)):
            return self.select_both(e), P_POST
        if isinstance(ct, NumericType) and not ct.is_scalar:
            n = ct.cols
            t = e.type
            if self.target.modern and isinstance(t, NumericType) and t.is_float:
                return f"mix({self.expr(e.otherwise)}, {self.expr(e.then)}, {self.expr(e.cond)})", P_POST
            c, a, b = (self.expr(x, P_POST) for x in (e.cond, e.then, e.otherwise))
            comps = [f"{c}.{k} ? {a}.{k} : {b}.{k}" for k in "xyzw"[:n]]
            return f"{self.gtype(t, e.span)}({', '.join(comps)})", P_POST
        return (f"{self.expr(e.cond, P_OR)} ? {self.expr(e.then, P_ASSIGN)} : {self.expr(e.otherwise, P_TERN)}",
                P_TERN)

    def select_both(self, e: N.Ternary) -> str:
        """`c ? a : b` whose branches change state (ir.nodes.changes_state), as SM 2/3 runs it: both branches
        evaluated (a, then b), then one chosen; GLSL's `?:` evaluates only the chosen one."""
        gt, bt = self.gtype(e.type, e.span), self.gtype(e.cond.type, e.span)
        return self.all_evaluated("fx_select", gt, (bt, gt, gt), "c{k} ? a{k} : b{k}", e.cond.type.cols,
                                  (e.cond, e.then, e.otherwise))

    def both_operands(self, e: N.Binary) -> str:
        """`a && b`, `a || b` with an operand that changes state: SM 2/3 evaluates both, GLSL's operators stop
        early."""
        bt = self.gtype(e.left.type, e.span)
        return self.all_evaluated({"&&": "fx_and", "||": "fx_or"}[e.op], bt, (bt, bt), f"a{{k}} {e.op} b{{k}}",
                                  e.left.type.cols, (e.left, e.right))

    def all_evaluated(self, name: str, ret: str, params: tuple, value: str, cols: int, args: tuple) -> str:
        """A call of helper `name` (parameters a, b, ... or c, a, b for a select, of the GLSL types `params`)
        returning `value` with `{k}` the component (component-wise where `cols` says the operands are vectors):
        a function's arguments are all evaluated, in order, once."""
        names = ("c", "a", "b") if len(params) == 3 else ("a", "b")
        parts = [value.format(k=f".{c}") for c in "xyzw"[:cols]] if cols else [value.format(k="")]
        body = f"{ret}({', '.join(parts)})" if cols else parts[0]
        signature = ", ".join(f"{t} {n}" for t, n in zip(params, names))
        self.helper(f"{name}:{signature}", f"{ret} {name}({signature}) {{ return {body}; }}")
        return f"{name}({', '.join(self.expr(x) for x in args)})"

    def expr_Assign(self, e: N.Assign):
        tt = e.target.type
        target = self.expr(e.target, P_UNARY)
        op = e.op
        if isinstance(e.target, N.MatrixSwizzle) and len(e.target.elements) > 1:
            raise self.unsupported("an assignment to a multi-element matrix swizzle", e.span)
        if op == "%=":
            return f"{target} = {self.modulo(e.target, e.value, tt, e.span)}", P_ASSIGN
        if op == "/=" and isinstance(tt, NumericType) and tt.base in ("int", "uint") and not tt.is_matrix \
                and isinstance(e.value.type, NumericType) and e.value.type.base == tt.base:
            return f"{target} = {self.int_division(e.target, e.value, tt, e.span)}", P_ASSIGN
        if op == "*=" and isinstance(tt, NumericType) and tt.is_matrix:
            v = e.value
            if isinstance(v, N.Convert) and v.kind == "splat":
                return f"{target} *= {self.expr(v.expr, P_ASSIGN)}", P_ASSIGN
            return f"{target} = matrixCompMult({target}, {self.expr(v)})", P_ASSIGN
        if op in ("&=", "|=", "^=", "<<=", ">>="):
            if N.has_effects(e.target):
                raise self.unsupported(f"'{op}' on a target with side effects", e.span)
            return f"{target} = {self.bitwise(op[:-1], e.target, e.value, tt, e.span)}", P_ASSIGN
        vt = e.value.type
        if op != "=" and isinstance(tt, NumericType) and isinstance(vt, NumericType) and vt.base != tt.base:
            # `i += 0.5` computes in float and converts back (HLSL); GLSL has no mixed-type compound assignment
            if N.has_effects(e.target):
                raise self.unsupported(f"'{op}' with a converted value on a target with side effects", e.span)
            wide = tt.with_base(vt.base)
            inner = f"{self.converted(self.expr(e.target), tt, wide, e.span)} {op[:-1]} {self.expr(e.value, P_MUL + 1)}"
            return f"{target} = {self.converted(inner, wide, tt, e.span)}", P_ASSIGN
        value = self.operand(e.value, P_ASSIGN) if op != "=" else self.expr(e.value, P_ASSIGN)
        return f"{target} {op} {value}", P_ASSIGN

    def expr_IncDec(self, e: N.IncDec):
        t = self.expr(e.target, P_POST)
        return (f"{e.op}{t}", P_UNARY) if e.prefix else (f"{t}{e.op}", P_POST)

    def expr_Construct(self, e: N.Construct):
        if self.emulated(e.type):
            return self.build_matrix(e.type, self.pieces(e.args), e.span), P_POST
        parts = []
        for a in e.args:
            at = a.type
            if isinstance(at, NumericType) and at.is_matrix:
                parts += self.matrix_rows(a)  # GLSL column i = HLSL row i
            else:
                parts.append(self.expr(a))
        return f"{self.gtype(e.type, e.span)}({', '.join(parts)})", P_POST

    def expr_InitList(self, e: N.InitList):
        return self.group(e.type, iter(e.elems), e.span), P_POST

    # ------------------------------------------------------------------ conversions of values
    def itype(self, t: NumericType) -> str:
        """The GLSL integer type of an int/uint value, for the bitwise operators of the targets that have them."""
        base = "uint" if t.base == "uint" else "int"
        return base if t.is_scalar else f"{base[0]}vec{t.cols}"

    def truncate(self, text: str, t: NumericType) -> str:
        """float -> int as D3D9 converts: truncation toward zero, the result still a float."""
        if self.target.modern:
            return f"trunc({text})"
        self.use_helper("fx_trunc", self.gtype(t, UNKNOWN_SPAN))
        return f"fx_trunc({text})"

    def converted(self, text: str, frm: NumericType, to: NumericType, span: Span) -> str:
        """`text` (of type `frm`) converted to the base of `to` (same shape)."""
        if to.base in ("int", "uint") and frm.base in ("float", "half", "double"):
            return self.truncate(text, to)
        gto = self.gtype(to, span)
        return text if self.gtype(frm, span) == gto else f"{gto}({text})"

    def expr_Convert(self, e: N.Convert):
        frm, to = e.expr.type, e.type
        if isinstance(to, StructType):  # (S)0: every field from the scalar
            return self.struct_from_scalar(to, e.expr, e.span), P_POST
        if not (isinstance(frm, NumericType) and isinstance(to, NumericType)):
            raise self.unsupported(f"a conversion from '{frm}' to '{to}'", e.span)
        gto = self.gtype(to, e.span)
        if e.kind == "base":
            if self.gtype(frm, e.span) == gto and not (to.base in ("int", "uint") and frm.is_float):
                return self.expr_passthrough(e.expr)
            return self.converted(self.expr(e.expr), frm, to, e.span), P_POST
        if e.kind == "splat":
            x = self.expr(e.expr)
            if self.emulated(to):  # every column of the padded matrix, padding included
                n = M.side(to.rows, to.cols)
                return f"{gto}({', '.join([f'vec{n}({x})'] * n)})", P_POST
            if to.is_matrix:
                col = f"vec{to.cols}({x})"
                return f"{gto}({', '.join([col] * to.rows)})", P_POST
            return f"{gto}({x})", P_POST
        if e.kind == "truncate" and frm.is_matrix and (self.emulated(frm) or self.emulated(to)
                                                        or self.column_texts(e.expr) is not None):
            if to.is_matrix:
                rows = self.matrix_rows(e.expr, to.rows, to.cols)
                return (M.from_rows(rows, to.rows, to.cols) if self.emulated(to) else f"{gto}({', '.join(rows)})",
                        P_POST)
            if to.cols > frm.cols:
                raise self.unsupported(f"a truncation of '{frm}' to '{to}' across rows", e.span)
            return self.matrix_rows(e.expr, 1, to.size)[0], P_POST
        if e.kind == "truncate":
            if to.is_scalar:
                if frm.is_matrix:
                    return M.elem(self.expr(e.expr, P_POST), 0, 0, M.side(frm.rows, frm.cols)), P_POST
                return f"{self.expr(e.expr, P_POST)}.x", P_POST
            if to.is_vector:
                return f"{self.expr(e.expr, P_POST)}.{'xyzw'[:to.cols]}", P_POST
            if self.target.non_square and not self.emulated(to):  # a matrix-from-matrix constructor (1.20)
                return f"{gto}({self.expr(e.expr)})", P_POST
            rows = self.matrix_rows(e.expr, to.rows, to.cols)
            return (M.from_rows(rows, to.rows, to.cols) if self.emulated(to) else f"{gto}({', '.join(rows)})",
                    P_POST)
        # "cast": same component count, different shape (float4 <-> float2x2): row-major order both ways
        if self.emulated(to) or self.emulated(frm) or self.column_texts(e.expr) is not None:
            if to.is_matrix:
                return self.build_matrix(to, self.pieces([e.expr]), e.span), P_POST
            return f"{gto}({', '.join(self.matrix_rows(e.expr))})", P_POST
        if frm.is_matrix:
            m = self.expr(e.expr, P_POST)
            return f"{gto}({', '.join(M.row(m, i, M.side(frm.rows, frm.cols)) for i in range(frm.rows))})", P_POST
        return f"{gto}({self.expr(e.expr)})", P_POST

    def struct_from_scalar(self, t: Type, x: N.Expr, span: Span) -> str:
        xs = self.expr(x)
        src = x.type

        def build(ft):
            if isinstance(ft, StructType):
                return f"{self.gtype(ft, span)}({', '.join(build(f.type) for f in ft.fields)})"
            if isinstance(ft, ArrayType):
                if not self.target.array_constructors:
                    raise self.unsupported("an array constructor", span)
                return f"{self.type_decl(ft, span)}({', '.join(build(ft.elem) for _ in range(ft.size))})"
            if isinstance(ft, NumericType):
                s = self.converted(xs, src, NumericType(ft.base), span)
                if ft.is_scalar:
                    return s
                if ft.is_matrix and self.emulated(ft):
                    return M.from_rows([f"{M.vec(ft.cols)}({s})"] * ft.rows, ft.rows, ft.cols)
                if ft.is_matrix:
                    return f"{self.gtype(ft, span)}({', '.join([f'vec{ft.cols}({s})'] * ft.rows)})"
                return f"{self.gtype(ft, span)}({s})"
            raise self.unsupported(f"a cast to a struct with a '{ft}' field", span)
        return build(t)

    # ------------------------------------------------------------------ non-square matrices on 110 / 100es
    def emulated(self, t) -> bool:
        """A non-square matrix type on a target without matCxR, or one of one row or column on every target
        (GLSL has no mat4x1): padded, back/glsl/matrices.py."""
        return isinstance(t, NumericType) and t.is_matrix and t.rows != t.cols and (
            not self.target.non_square or 1 in (t.rows, t.cols))

    def use(self, helper) -> str:
        name, text = helper
        self.helper(text, text)  # keyed by the text: the overloads of one name are separate helpers
        return name

    def column_texts(self, e: N.Expr):
        """The column vectors of a uniform matrix kept in the column form (the variable, or an element of the
        array), or None for any other expression."""
        var = index = None
        if isinstance(e, N.VarRef):
            var = e.var
        elif isinstance(e, N.Index) and isinstance(e.base, N.VarRef):
            var, index = e.base.var, e.index
        shape = self.gen.columns.get(id(var)) if var is not None else None
        if shape is None or (index is None) != (shape[2] is None):
            return None
        _, c, _ = shape
        name = self.namer.of(var, var.name)
        if index is None:
            return [f"{name}[{j}]" for j in range(c)]
        k = static_value(index)
        if isinstance(k, (int, float)) and not isinstance(k, bool):
            return [f"{name}[{c * int(k) + j}]" for j in range(c)]
        if N.has_effects(index):
            raise self.unsupported("an index with side effects into a non-square uniform matrix array", e.span)
        idx = self.index_text(index)
        return [f"{name}[{c} * {idx} + {j}]" for j in range(c)]

    def column_view(self, e: N.Expr):
        """column_texts of a uniform in the column form, or of its truncation ((float3x3)bones[i]): the
        columns kept, each cut to the rows kept."""
        if isinstance(e, N.Convert) and e.kind == "truncate" and e.type.is_matrix:
            cols = self.column_texts(e.expr)
            if cols is None:
                return None
            return [M.head(c, e.type.rows, e.expr.type.rows) for c in cols[:e.type.cols]]
        return self.column_texts(e)

    def matrix_rows(self, e: N.Expr, r: int = 0, c: int = 0) -> list:
        """The first r HLSL rows of a matrix expression, each cut to c components (default: all)."""
        t = e.type
        r, c = r or t.rows, c or t.cols
        cols = self.column_texts(e)
        if cols is not None:
            n = e.type.rows
            return [M.comp(cols[0], i, n) if c == 1 else
                    f"vec{c}({', '.join(M.comp(cols[j], i, n) for j in range(c))})" for i in range(r)]
        if r > 1 and N.has_effects(e):
            raise self.unsupported("a matrix expression with side effects taken apart row by row", e.span)
        m = self.expr(e, P_POST)
        width = M.side(t.rows, t.cols) if self.emulated(t) else t.cols
        return [M.head(M.row(m, i, M.side(t.rows, t.cols)), c, width) for i in range(r)]

    def build_matrix(self, t: NumericType, pieces: list, span: Span) -> str:
        """A matrix of type t from (text, components, node) pieces in HLSL row-major order."""
        if not self.emulated(t):
            return f"{self.gtype(t, span)}({', '.join(p[0] for p in pieces)})"
        rows, cur, fill = [], [], 0
        for text, size, node in pieces:
            off = 0
            while off < size:
                take = min(size - off, t.cols - fill)
                if take == size:
                    cur.append(text)
                else:  # the piece spans rows: its components are read one swizzle per row
                    if node is not None and N.has_effects(node):
                        raise self.unsupported("a constructor argument with side effects that spans matrix rows",
                                               span)
                    cur.append(f"{text}.{M.SWZ[off:off + take]}")
                off += take
                fill += take
                if fill == t.cols:
                    rows.append(cur[0] if len(cur) == 1 and take == t.cols else f"vec{t.cols}({', '.join(cur)})")
                    cur, fill = [], 0
        return M.from_rows(rows, t.rows, t.cols)

    def pieces(self, args) -> list:
        """Constructor arguments as (text, components, node), matrices row by row."""
        out = []
        for a in args:
            at = a.type
            if isinstance(at, NumericType) and at.is_matrix:
                out += [(row, at.cols, None) for row in self.matrix_rows(a)]
            else:
                out.append((self.expr(a, P_POST), at.size if isinstance(at, NumericType) else 1, a))
        return out
