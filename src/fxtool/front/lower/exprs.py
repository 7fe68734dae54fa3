"""Lowering of expressions: names, swizzles, operators, assignments (targets: lvalues.py), casts, constructors."""
from __future__ import annotations

import re

from ...diagnostics import Span
from ...ir import intrinsics
from ...ir import nodes as N
from ...ir.types import (BOOL, ERROR, INT, STRING, UINT, ArrayType, NumericType, StructType, Type, leaf_types,
                         promote, vector)
from ...proc.constfold import const_value
from ..lalr import Token, Tree
from ...codes import E_ARGS, E_DIV_ZERO, E_LEXICAL, E_SWIZZLE, E_TYPE, E_UNDECLARED
from .util import cast_counts_fit, flat_numeric, is_aggregate, same_type

SWIZZLE_SETS = ("xyzw", "rgba")


class ExprLowering:
    """Expressions: the `expr_<rule>` handlers (calls: calls.py), l-values, initializer lists and the flattening of
    values into their scalar components."""

    def expr(self, t) -> N.Expr:
        """The typed expression of a parse-tree node: a bare token, or what its rule's `expr_<rule>` gives."""
        if isinstance(t, Token):
            return self.token_expr(t)
        fn = getattr(self, "expr_" + t.data, None)
        if fn is None:  # a form the grammar allows elsewhere (`sampler_state {...}`, `compile ...`) used as a value
            what = {"sampler_state": "a sampler_state block", "compile_value": "a compile expression"}
            self.error(E_TYPE, f"{what.get(t.data, repr(t.data))} cannot be used as a value here", self.span(t))
            return self.bad(self.span(t))
        return fn(t)

    def token_expr(self, tok: Token) -> N.Expr:
        sp = self.span(tok)
        if tok.type == "FLOAT":
            s = str(tok)
            base = "half" if s[-1] in "hH" else "double" if s[-1] in "lL" else "float"
            return N.Literal(NumericType(base), sp, float(s.rstrip("fFhHlL")))
        if tok.type == "INT":
            s = str(tok)
            return N.Literal(UINT if "u" in s.lower() else INT, sp, self.literal_value(tok))
        if tok.type == "BOOL_LIT":
            return N.Literal(BOOL, sp, str(tok).lower() == "true")
        if tok.type == "IDENT":
            return self.expr_name(Tree("name", [tok]))
        raise AssertionError(tok.type)

    def literal_value(self, tok: Token):
        s = str(tok)
        if tok.type == "FLOAT":
            return float(s.rstrip("fFhHlL"))
        if tok.type == "INT":
            s2 = s.rstrip("uUlL")
            if s2[:2] in ("0x", "0X"):
                return int(s2, 16)
            if len(s2) > 1 and s2[0] == "0":  # octal, as in C
                if "8" in s2 or "9" in s2:
                    self.error(E_LEXICAL, f"invalid digit in the octal literal '{s}'", self.span(tok))
                    return 0
                return int(s2, 8)
            return int(s2)
        if tok.type == "BOOL_LIT":
            return s.lower() == "true"
        return s

    def expr_float_lit(self, t):
        return self.token_expr(t.children[0])

    expr_int_lit = expr_float_lit
    expr_bool_lit = expr_float_lit

    def expr_string_lit(self, t):
        return N.Literal(STRING, self.span(t), "".join(_unquote(str(s)) for s in t.children))

    def expr_name(self, t):
        tok = t.children[0]
        var = self.lookup(str(tok))
        sp = self.span(tok)
        if var is None:
            if str(tok) in self.functions or intrinsics.is_intrinsic(str(tok)):
                self.error(E_TYPE, f"function '{tok}' used as a value", sp)
            else:
                self.error(E_UNDECLARED, f"undeclared identifier '{tok}'", sp)
            return self.bad(sp)
        return N.VarRef(var.type, sp, var)

    def expr_member(self, t):
        base = self.expr(t.children[0])
        name_tok = t.children[1]
        name = str(name_tok)
        sp = _join(base.span, self.span(name_tok))
        bt = base.type
        if bt is ERROR:
            return self.bad(sp, base)
        if isinstance(bt, StructType):
            f = bt.field(name)
            if f is None:
                self.error(E_SWIZZLE, f"struct '{bt.name}' has no field '{name}'", self.span(name_tok))
                return self.bad(sp)
            return N.Member(f.type, sp, base, f)
        if isinstance(bt, NumericType) and not bt.is_matrix:
            idx = _swizzle_indices(name, bt.size)
            if idx is None:
                self.error(E_SWIZZLE, f"invalid swizzle '.{name}' on '{bt}'", self.span(name_tok))
                return self.bad(sp)
            return N.Swizzle(vector(bt.base, len(idx)), sp, base, idx, name)
        if isinstance(bt, NumericType) and bt.is_matrix:
            els = _matrix_swizzle(name, bt.rows, bt.cols)
            if els is None:
                self.error(E_SWIZZLE, f"invalid matrix swizzle '.{name}' on '{bt}'", self.span(name_tok))
                return self.bad(sp)
            return N.MatrixSwizzle(vector(bt.base, len(els)), sp, base, els, name)
        self.error(E_SWIZZLE, f"'{bt}' has no member '{name}'", self.span(name_tok))
        return self.bad(sp)

    def expr_index(self, t):
        base = self.expr(t.children[0])
        idx = self.expr(t.children[1])
        sp = self.span(t)
        if base.type is ERROR or idx.type is ERROR:
            return self.bad(sp, base, idx)
        bt = base.type
        if not (isinstance(idx.type, NumericType) and idx.type.is_scalar and idx.type.spelled != "vector"):
            one = isinstance(idx.type, NumericType) and idx.type.spelled == "vector"  # int1: a vector to fxc
            self.error(E_TYPE, f"index must be a scalar, not '{f'{idx.type.base}1' if one else idx.type}'", idx.span)
            return self.bad(sp)
        idx = self.convert(idx, INT) if idx.type.base not in ("int", "uint") else idx
        count = bt.size if isinstance(bt, ArrayType) else bt.rows if isinstance(bt, NumericType) and bt.is_matrix \
            else bt.cols if isinstance(bt, NumericType) and bt.is_vector else None
        k = const_value(idx)
        if count and isinstance(k, (int, float)) and not isinstance(k, bool) and not 0 <= k < count:
            self.error(E_TYPE, f"index {k:g} is out of bounds for '{bt}'", idx.span)
            return self.bad(sp)
        elem = bt.elem if isinstance(bt, ArrayType) else bt.row_type() if isinstance(bt, NumericType) and \
            bt.is_matrix else NumericType(bt.base) if isinstance(bt, NumericType) and bt.is_vector else None
        if elem is not None:
            if k is None and N.has_effects(base) and self.func is not None:
                # fxc evaluates the index before the value it indexes (side-effects.shader_test: `f()[f().x]`)
                tmp = self.temp(idx.type, None, sp)
                self.pending.append(tmp)
                first = N.Assign(idx.type, sp, "=", N.VarRef(idx.type, sp, tmp), idx)
                return N.Binary(elem, sp, ",", first, N.Index(elem, sp, base, N.VarRef(idx.type, sp, tmp)))
            return N.Index(elem, sp, base, idx)
        once = (isinstance(base, N.Swizzle) and base.text == "[0]") or \
            (isinstance(base, N.Index) and isinstance(base.base.type, NumericType) and base.base.type.is_vector)
        if isinstance(bt, NumericType) and bt.is_scalar and const_value(idx) == 0 and not once:
            # fxc: a float1 is a one-component vector, `f[0]` its component (which cannot be indexed again)
            return N.Swizzle(NumericType(bt.base), sp, base, (0,), "[0]")
        self.error(E_TYPE, f"cannot index a value of type '{bt}'", sp)
        return self.bad(sp)

    def expr_unop(self, t):
        op = str(t.children[0])
        e = self.expr(t.children[1])
        sp = self.span(t)
        if e.type is ERROR:
            return self.bad(sp, e)
        if not isinstance(e.type, NumericType):
            self.error(E_TYPE, f"operator '{op}' needs a numeric operand, not '{e.type}'", sp)
            return self.bad(sp)
        if op == "!":
            return N.Unary(e.type.with_base("bool"), sp, op, self.convert(e, e.type.with_base("bool")))
        if op == "~":
            if e.type.base not in ("int", "uint"):
                self.error(E_TYPE, f"operator '~' needs an integer operand, not '{e.type}'", sp)
                return self.bad(sp)
            return N.Unary(e.type, sp, op, e)
        if e.type.base == "bool":
            e = self.convert(e, e.type.with_base("int"))
        if op == "-" and isinstance(e, N.Literal) and not isinstance(e.value, bool):
            return N.Literal(e.type, sp, -e.value)
        return N.Unary(e.type, sp, op, e)

    def expr_pre_incdec(self, t):
        return self._incdec(t, str(t.children[0]), t.children[1], True)

    def expr_post_incdec(self, t):
        return self._incdec(t, str(t.children[1]), t.children[0], False)

    def _incdec(self, t, op, target_node, prefix):
        target = self.expr(target_node)
        sp = self.span(t)
        if target.type is ERROR:
            return self.bad(sp)
        target = self.cast_target(target)
        self.check_lvalue(target)
        if not isinstance(target.type, NumericType):
            self.error(E_TYPE, f"operator '{op}' needs a numeric operand", sp)
            return self.bad(sp)
        return N.IncDec(target.type, sp, op, target, prefix)

    def expr_binop(self, t):
        left = self.expr(t.children[0])
        op = str(t.children[1])
        right = self.expr(t.children[2])
        return self.binary(op, left, right, self.span(t))

    def binary(self, op: str, left: N.Expr, right: N.Expr, sp: Span) -> N.Expr:
        if left.type is ERROR or right.type is ERROR:
            return self.bad(sp, left, right)
        lt, rt = left.type, right.type
        if not (isinstance(lt, NumericType) and isinstance(rt, NumericType)):
            self.error(E_TYPE, f"operator '{op}' cannot combine '{lt}' and '{rt}'", sp)
            return self.bad(sp)
        shape = self.common_shape(lt, rt, sp, op)
        if shape is None:
            return self.bad(sp)
        if op in ("&&", "||"):
            base = "bool"
        elif op in ("&", "|", "^", "<<", ">>"):
            base = promote(lt.base, rt.base)
            if base not in ("int", "uint", "bool"):
                self.error(E_TYPE, f"operator '{op}' needs integer operands, not '{lt}' and '{rt}'", sp)
                return self.bad(sp)
            base = "int" if base == "bool" else base
        else:
            base = promote(lt.base, rt.base)
            if base == "bool" and op in ("+", "-", "*", "/", "%", "<", ">", "<=", ">="):
                base = "int"
        ot = NumericType(base, *shape)
        left, right = self.convert(left, ot), self.convert(right, ot)
        if op in ("/", "%") and base in ("int", "uint") and _has_zero(const_value(right)):
            self.error(E_DIV_ZERO, f"integer {'division' if op == '/' else 'modulo'} by constant zero", right.span)
            return self.bad(sp)
        rtype = ot.with_base("bool") if op in ("<", ">", "<=", ">=", "==", "!=", "&&", "||") else ot
        return N.Binary(rtype, sp, op, left, right)

    def common_shape(self, a: NumericType, b: NumericType, sp: Span, what: str):
        """Shape both operands convert to: a scalar splats; a vector and a matrix of its component count, or of
        one row or column, combine as vectors; otherwise the smaller shape (fxc truncates)."""
        if a.is_scalar:
            return (b.rows, b.cols)
        if b.is_scalar:
            return (a.rows, a.cols)
        if a.is_matrix != b.is_matrix:  # fxc: as a vector where the counts match or the matrix is one row/column
            v, m = (a, b) if b.is_matrix else (b, a)
            if v.cols == m.components:
                return (0, v.cols)
            if m.rows == 1 or m.cols == 1:
                return (0, min(v.cols, m.components))
            self.error(E_TYPE, f"operator '{what}' cannot combine '{a}' and '{b}'", sp)
            return None
        if a.is_matrix and (a.rows - b.rows) * (a.cols - b.cols) < 0:  # fxc: one must fit inside the other
            self.error(E_TYPE, f"operator '{what}' cannot combine '{a}' and '{b}'", sp)
            return None
        return (min(a.rows, b.rows), min(a.cols, b.cols))

    def expr_ternary(self, t):
        cond = self.expr(t.children[0])
        a = self.expr(t.children[1])
        b = self.expr(t.children[2])
        sp = self.span(t)
        if ERROR in (cond.type, a.type, b.type):
            return self.bad(sp, cond, a, b)
        if isinstance(a.type, NumericType) and isinstance(b.type, NumericType) and isinstance(cond.type, NumericType):
            shape = self.common_shape(a.type, b.type, sp, "?:")
            if shape is None:
                return self.bad(sp)
            cond_shape = (cond.type.rows, cond.type.cols)
            if not cond.type.is_scalar and shape[1] and cond_shape != shape \
                    and not (cond_shape[1] == shape[1] and {cond_shape[0], shape[0]} == {0, 1}):
                # fxc: a non-scalar condition has the branches' shape, or is its vector/one-row-matrix twin
                self.error(E_TYPE, f"a '{cond.type}' condition cannot select between '{a.type}' and '{b.type}'",
                           cond.span)
                return self.bad(sp)
            if ((cond.type.is_vector and shape[0] == 1) or (cond.type.rows == 1 and shape[0] == 0)) \
                    and cond.type.cols >= shape[1]:
                # fxc: a vector condition selects the components of one-row matrices, which keep their type (and
                # a one-row matrix condition those of vectors)
                ot = NumericType(promote(a.type.base, b.type.base), *shape)
                return N.Ternary(ot, sp, self.convert(cond, NumericType("bool", *shape)), self.convert(a, ot),
                                 self.convert(b, ot))
            if not cond.type.is_scalar and cond.type.is_matrix != (shape[0] > 0):
                self.error(E_TYPE, f"a '{cond.type}' condition cannot select between '{a.type}' and '{b.type}'",
                           cond.span)
                return self.bad(sp)
            if not cond.type.is_scalar:
                shape = self.common_shape(cond.type, NumericType("float", *shape), sp, "?:")
                if shape is None:
                    return self.bad(sp)
            ot = NumericType(promote(a.type.base, b.type.base), *shape)
            ct = NumericType("bool", *shape) if not cond.type.is_scalar else BOOL
            return N.Ternary(ot, sp, self.convert(cond, ct), self.convert(a, ot), self.convert(b, ot))
        if isinstance(cond.type, NumericType) and cond.type.is_scalar and same_type(a.type, b.type):
            return N.Ternary(a.type, sp, self.convert(cond, BOOL), a, b)
        self.error(E_TYPE, f"'?:' branches have incompatible types '{a.type}' and '{b.type}'", sp)
        return self.bad(sp)

    def expr_assign(self, t):
        target = self.expr(t.children[0])
        op = str(t.children[1])
        value = self.expr(t.children[2])
        sp = self.span(t)
        if target.type is ERROR:
            return self.bad(sp, value)
        if value.type is ERROR:  # still a write of the target: no read-before-assign or unused-local cascades
            return N.Assign(target.type, sp, op, target, value)
        written = target.type
        target = self.cast_target(target)
        parts = self.cast_parts(target)
        if parts is not None:
            return self.spread_assign(target.type, parts, op, value, sp)
        self.check_lvalue(target)
        if op != "=":
            # `a op= b` types as `a = a op b`, converted back to the target type
            comb = self.binary(op[:-1], target, value, sp)
            if comb.type is ERROR:
                return comb
            value = comb.right
            if isinstance(target.type, NumericType) and isinstance(value.type, NumericType) \
                    and value.type.components > target.type.components:
                value = self.convert(value, NumericType(value.type.base, target.type.rows, target.type.cols))
            value = self.convert(value, target.type if not isinstance(target.type, NumericType)
                                 else target.type.with_base(value.type.base) if isinstance(value.type, NumericType)
                                 else target.type)
            return N.Assign(target.type, sp, op, target, value)
        return N.Assign(target.type, sp, op, target, self.write_through(value, written, target))

    def expr_comma(self, t):
        left = self.expr(t.children[0])
        right = self.expr(t.children[1])
        return N.Binary(right.type, self.span(t), ",", left, right)

    def expr_cast(self, t):
        ty = self.array_type(self.type_of(t.children[0]), t.children[1])
        e = self.expr(t.children[2])
        sp = self.span(t)
        if ty is ERROR or e.type is ERROR:
            return self.bad(sp, e)
        if isinstance(ty, ArrayType) and isinstance(e.type, NumericType) and not same_type(ty, e.type):
            return self.array_cast(e, ty, sp)
        if (is_aggregate(ty) or is_aggregate(e.type)) and not cast_counts_fit(e.type, ty):
            self.error(E_TYPE, f"cannot cast '{e.type}' to '{ty}': a matrix of several rows (or, as the source, "
                       "columns) converts only to or from as many components", sp)
            return self.bad(sp)
        return self.convert(e, ty, explicit=True, span=sp)

    def array_cast(self, e: N.Expr, ty: ArrayType, sp: Span) -> N.Expr:
        """`(float[4])v`, `(int[4])v`: fxc reinterprets a vector's (or matrix's) components as array elements."""
        leaves = list(leaf_types(ty))
        comps = self.components(e)
        if len(leaves) > len(comps) or not all(isinstance(t, NumericType) for t in leaves) \
                or not cast_counts_fit(e.type, ty):  # more components than elements: the rest is dropped
            self.error(E_TYPE, f"cannot cast '{e.type}' to '{ty}' ({len(comps)} components, {len(leaves)} "
                       "elements)", sp)
            return self.bad(sp)
        return N.InitList(ty, sp, [self.convert(c, lt, explicit=True) for c, lt in zip(comps, leaves)])

    def expr_construct(self, t):
        ty = self.type_of(t.children[0])
        sp = self.span(t)
        args = [self.expr(a) for a in t.children[1].children if a is not None]
        if ty is ERROR or any(a.type is ERROR for a in args):
            return self.bad(sp, *args)
        # struct and array arguments take part with their components, in order (fxc flattens them)
        args = [c for a in args for c in (self.components(a) if is_aggregate(a.type) and flat_numeric(a.type) else [a])]
        if not isinstance(ty, NumericType):
            self.error(E_TYPE, f"'{ty}' cannot be constructed with '(...)'", sp)
            return self.bad(sp)
        for a in args:
            if not isinstance(a.type, NumericType):
                self.error(E_TYPE, f"constructor argument of type '{a.type}' is not numeric", a.span)
                return self.bad(sp)
        total = sum(a.type.components for a in args)
        if len(args) == 1 and args[0].type.is_scalar and ty.components > 1:
            return self.convert(args[0], ty, span=sp)  # float3(0): splat
        if total != ty.components:
            self.error(E_ARGS, f"'{ty}' needs {ty.components} components, {total} given", sp)
            return self.bad(sp)
        conv = [self.convert(a, a.type.with_base(ty.base)) for a in args]
        if len(conv) == 1 and same_type(conv[0].type, ty):
            return conv[0]
        return N.Construct(ty, sp, conv)

    def init_list(self, node: Tree, ty: Type) -> N.Expr:
        sp = self.span(node)
        # Flatten to scalar components, nested braces too (fxc reads `{1, {{2, {3}}, 4}}` as 1, 2, 3, 4), then
        # regroup per the target type (C brace elision).
        flat = self.init_components(node)
        if any(e.type is ERROR for e in flat):
            return self.bad(sp, *flat)
        if isinstance(ty, ArrayType) and ty.size == 0:
            # `float a[] = {...}`: the size comes from the initializer (whole elements only)
            per = len(list(leaf_types(ty.elem)))
            if per and flat and len(flat) % per == 0:
                ty = ArrayType(ty.elem, len(flat) // per)
        leaves = list(leaf_types(ty))
        if len(flat) != len(leaves):
            self.error(E_ARGS, f"initializer has {len(flat)} components, '{ty}' needs {len(leaves)}", sp)
            return self.bad(sp)
        return N.InitList(ty, sp, [self.convert(e, lt) for e, lt in zip(flat, leaves)])

    def init_components(self, node: Tree) -> list:
        flat = []
        for c in node.children:
            if c is None:
                continue
            if isinstance(c, Tree) and c.data == "init_list":
                flat.extend(self.init_components(c))
            else:
                flat.extend(self.components(self.expr(c)))
        return flat

    def components(self, e: N.Expr) -> list:
        """Scalar components of an expression (initializer lists, aggregate casts and constructors): vectors,
        matrices row by row, struct fields and array elements in order, as typed sub-expressions."""
        t = e.type
        if isinstance(e, N.InitList):
            return list(e.elems)
        if self.func is not None and _splits(t) and N.has_effects(e):
            # `(float4)f(x)`, `(S)a[i++]`: evaluated once, into a temporary the first component assigns
            tmp = self.temp(t, None, e.span)
            self.pending.append(tmp)
            comps = self.components(N.VarRef(t, e.span, tmp))
            first = comps[0]
            comps[0] = N.Binary(first.type, e.span, ",", N.Assign(t, e.span, "=", N.VarRef(t, e.span, tmp), e), first)
            return comps
        if isinstance(t, StructType):
            return [c for f in t.fields for c in self.components(N.Member(f.type, e.span, e, f))]
        if isinstance(t, ArrayType):
            return [c for i in range(t.size) for c in self.components(
                N.Index(t.elem, e.span, e, N.Literal(INT, e.span, i)))]
        if not isinstance(t, NumericType) or t.is_scalar:
            return [e]
        if t.is_vector:
            return [N.Swizzle(NumericType(t.base), e.span, e, (i,), "xyzw"[i]) for i in range(t.cols)]
        return [N.MatrixSwizzle(NumericType(t.base), e.span, e, ((r, c),), f"_m{r}{c}")
                for r in range(t.rows) for c in range(t.cols)]


def _splits(t: Type) -> bool:
    """Whether `components` splits a value of type `t` into more than one part."""
    if isinstance(t, (StructType, ArrayType)):
        return len(list(leaf_types(t))) > 1
    return isinstance(t, NumericType) and t.components > 1


def _has_zero(v) -> bool:
    """A constant value (scalar or tuple of components) with a zero component."""
    if isinstance(v, tuple):
        return any(_has_zero(x) for x in v)
    return isinstance(v, (int, float)) and not isinstance(v, bool) and v == 0


def _swizzle_indices(name: str, size: int) -> tuple | None:
    if not 1 <= len(name) <= 4:
        return None
    for letters in SWIZZLE_SETS:
        if all(c in letters for c in name):
            idx = tuple(letters.index(c) for c in name)
            if all(i < size for i in idx):
                return idx
            return None
    return None


def _matrix_swizzle(name: str, rows: int, cols: int) -> tuple | None:
    """`_m00_m11` (zero-based) or `_11_22` (one-based) → ((0, 0), (1, 1))."""
    if not name.startswith("_"):
        return None
    parts = name[1:].split("_")
    if len({p.startswith("m") for p in parts}) > 1:  # fxc: `_m00` and `_11` forms do not mix in one swizzle
        return None
    out = []
    for p in parts:
        if len(p) == 3 and p[0] == "m" and p[1:].isdigit():
            r, c = int(p[1]), int(p[2])
        elif len(p) == 2 and p.isdigit():
            r, c = int(p[0]) - 1, int(p[1]) - 1
        else:
            return None
        if not (0 <= r < rows and 0 <= c < cols):
            return None
        out.append((r, c))
    return tuple(out) if 1 <= len(out) <= 4 else None


def _join(a: Span, b: Span) -> Span:
    if a.file != b.file:
        return a
    return Span(a.file, a.line, a.col, b.end_line, b.end_col)


_ESCAPES = {"n": "\n", "t": "\t", "r": "\r", "a": "\a", "b": "\b", "f": "\f", "v": "\v", "\\": "\\", "'": "'",
            '"': '"', "?": "?"}
_ESCAPE = re.compile(r"\\(?:x([0-9A-Fa-f]+)|([0-7]{1,3})|(.))", re.S)


def _escape(m) -> str:
    hex_digits, octal_digits, char = m.groups()
    if hex_digits is not None:  # as in C, \x takes every hex digit that follows; a char holds 8 bits
        return chr(int(hex_digits, 16) & 0xFF)
    if octal_digits is not None:
        return chr(int(octal_digits, 8) & 0xFF)
    return _ESCAPES.get(char, "\\" + char)  # an unknown escape (`\q`, a bare `\x`) stays as written


def _unquote(s: str) -> str:
    r"""The value of a string literal with its C escapes (`\n`, `\x41`, `\101`, ...) resolved."""
    body = s[1:-1]
    return _ESCAPE.sub(_escape, body) if "\\" in body else body

