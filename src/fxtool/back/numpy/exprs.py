"""Expressions in generated NumPy code: values, operators, swizzles and indexing, conversions, and stores.

Every method returns the code of a value; what must run first (a temporary, a store under the lane mask) it
emits. A constant vector or matrix is a hoisted module constant with a lane axis of 1, which broadcasts.
"""
from __future__ import annotations

import re

from ...diagnostics import error
from ...ir import nodes as N
from ...ir.types import ArrayType, NumericType, StructType, TextureType
from ...proc import constfold
from ...codes import E_UNSUPPORTED
from .decls import comp_shape, rank


def _is_atomic(s: str) -> bool:
    """Is Python code `s` one operand as it stands (no top-level operator or space)?"""
    if s.startswith(("-", "~")):
        return False
    depth = 0
    for ch in s:
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        elif ch == " " and depth == 0:
            return False
    return True


def paren(s: str) -> str:
    """`s` parenthesized unless it is atomic."""
    return s if _is_atomic(s) else f"({s})"


# integer expressions emitted as their folded value where float32 evaluation could differ (a constructor or
# conversion of them folds as a whole in expr_Construct / expr_Convert)
FOLDED_INT = (N.Literal, N.Unary, N.Binary, N.VarRef)


class ExprWriter:
    """The function writer's expressions and stores (a mixin of program.NumpyFunctionWriter; `expr_<Node>`)."""

    # ------------------------------------------------------------------ assignment
    def value_copy(self, e):
        """An expression's value for storing: structs and arrays are copied (value semantics)."""
        code = self.expr(e)
        t = e.type
        if isinstance(t, (StructType, ArrayType)) and isinstance(e, (N.VarRef, N.Member, N.Index)):
            return f"_rt.copy({self.gen.desc(t)}, {code})"
        return code

    def assign(self, e):
        t = e.target.type
        if e.op == "=":
            value = self.value_copy(e.value)
        else:
            op = e.op[:-1]
            cur = self.expr(e.target)
            rhs = self.expr(e.value)
            tgt_base = t.base if isinstance(t, NumericType) else "float"
            val_base = e.value.type.base if isinstance(e.value.type, NumericType) else tgt_base
            value = self.binop(op, cur, rhs, val_base, e.value.type, e)
            if val_base != tgt_base:
                value = self.convert_base(value, val_base, tgt_base)
        self.store(e.target, value, self.mask)

    def incdec(self, e, want_value):
        cur = self.expr(e.target)
        old = None
        if want_value and not e.prefix:
            old = self.new_tmp()
            self.emit(f"{old} = {cur}")
            cur = old
        value = f"{paren(cur)} {'+' if e.op == '++' else '-'} 1"
        self.store(e.target, value, self.mask)
        if want_value:
            return old if old else self.value_now(self.expr(e.target))
        return None

    def store(self, target, value, mask):
        """Write `value` to an l-value under `mask`."""
        t = target.type
        if isinstance(target, N.VarRef):
            self.store_var(self.name_of(target.var), value, t, mask)
            return
        if isinstance(target, N.Member):
            base = self.expr(target.base)
            self.store_var(f"{base}.{self.gen.namer.member(target.field.name)}", value, t, mask)
            return
        if isinstance(target, N.Swizzle):
            bt = target.base.type
            if bt.is_scalar:
                self.store(target.base, value, mask)
                return
            cur = self.expr(target.base)
            self.store(target.base, f"_rt.swz_set({cur}, {tuple(target.indices)!r}, {value})", mask)
            return
        if isinstance(target, N.MatrixSwizzle):
            cur = self.expr(target.base)
            self.store(target.base, f"_rt.mswz_set({cur}, {tuple(target.elements)!r}, {value})", mask)
            return
        if isinstance(target, N.Index):
            bt = target.base.type
            if isinstance(bt, NumericType):
                cur = self.expr(target.base)
                idx = self.expr(target.index)
                self.store(target.base, f"_rt.vindex_set({cur}, {idx}, {value}, {rank(bt)})", mask)
                return
            # array (a Python list)
            lst = self.expr(target.base)
            cv = self.const_value(target.index)
            if isinstance(cv, int) and not isinstance(cv, bool):
                self.store_var(f"{lst}[{max(0, min(cv, bt.size - 1))}]", value, t, mask)
                return
            idx = self.expr(target.index)
            if not self.varying(target.index):
                self.store_var(f"{lst}[_rt.ci({idx}, {bt.size})]", value, t, mask)
                return
            val = self.new_tmp()
            self.emit(f"{val} = {value}")
            k = self.new_tmp("_k")
            mk = self.new_tmp("_m")
            self.emit(f"for {k} in range({bt.size}):")
            self.depth += 1
            cond = f"(np.clip({idx}, 0, {bt.size - 1}) == {k})"
            self.emit(f"{mk} = {cond}" if mask is None else f"{mk} = {mask} & {cond}")
            self.store_var(f"{lst}[{k}]", val, t, mk)
            self.depth -= 1
            return
        raise error(E_UNSUPPORTED, "unsupported assignment target", target.span)

    # ------------------------------------------------------------------ expressions
    def expr_value(self, e):
        return self.expr(e)

    def nan_checked(self, code, e):
        """In NaN-check mode, record the first site where a float result is NaN/Inf."""
        if not self.gen.nan_checks or not isinstance(e.type, NumericType) or not e.type.is_float:
            return code
        if self.fn is None:
            return code
        site = self.gen.site(e.span)
        return f"_rt.check(_st, {code}, {site}, {rank(e.type)}, {self.mask})"

    def literal(self, v, t):
        if isinstance(v, bool) or (isinstance(t, NumericType) and t.base == "bool"):
            return "True" if v else "False"
        f = float(int(v)) if isinstance(t, NumericType) and t.base in ("int", "uint") else float(v)
        if f != f:
            return "np.nan"
        if f in (float("inf"), float("-inf")):
            return "np.inf" if f > 0 else "(-np.inf)"
        # a typed scalar, so that arithmetic on constants rounds as the shader's dtype does (a Python float
        # would compute in float64); ints are whole-number floats, as SM 2/3 holds them
        return f"_dt({f!r})"

    def const_array(self, v, t):
        flat = list(v) if isinstance(v, tuple) else [v]
        if t.base == "bool":
            vals = [bool(x) for x in flat]
        elif t.base in ("int", "uint"):
            vals = [int(x) for x in flat]
        else:
            vals = [float(x) for x in flat]
        # components first, then a lane axis of 1 that broadcasts against any batch
        code = f"np.array({vals!r}, {self.gen.np_dtype(t.base)}).reshape({comp_shape(t) + (1,)!r})"
        return self.gen.const(code)

    def const_value(self, e):
        """The compile-time value of `e` (proc.constfold); where an integer in it is beyond float32's exact range,
        with the int locals fxc propagates (constfold.constant_locals)."""
        known = self.gen.known if constfold.beyond_float32(e, self.gen.known) else None
        return constfold.const_value(e, known)

    def expr(self, e) -> str:
        if isinstance(e, FOLDED_INT) and isinstance(e.type, NumericType) and e.type.base in ("int", "uint") \
                and constfold.beyond_float32(e, self.gen.known):
            cv = constfold.const_value(e, self.gen.known)  # fxc folds integer constants exactly (32 bits)
            if cv is not None:
                return self.literal(cv, e.type) if not isinstance(cv, tuple) else self.const_array(cv, e.type)
        m = getattr(self, "expr_" + type(e).__name__, None)
        if m is None:
            raise error(E_UNSUPPORTED, f"expression '{type(e).__name__}' is not supported", e.span)
        return m(e)

    def expr_Literal(self, e):
        return self.literal(e.value, e.type)

    def expr_VarRef(self, e):
        v = e.var
        if isinstance(v.type, TextureType):
            return "None"  # a texture as a value (a struct field, an argument): lookups name uniform globals only
        name = self.name_of(v)
        if (isinstance(v.type, ArrayType) and v.kind == "global" and v.is_uniform
                and isinstance(v.type.elem, NumericType)):
            return f"list({name})"  # a uniform ndarray used as a whole array value
        return name

    def _uniform_array(self, e):
        return (isinstance(e, N.VarRef) and isinstance(e.var.type, ArrayType) and e.var.kind == "global"
                and e.var.is_uniform and isinstance(e.var.type.elem, NumericType))

    def expr_Swizzle(self, e):
        bt = e.base.type
        b = self.expr(e.base)
        idx = tuple(e.indices)
        n = len(idx)
        if bt.is_scalar:
            return b if n == 1 else f"_rt.splat({b}, ({n},))"
        if n == 1:
            return f"{paren(b)}[{idx[0]}]"
        if idx == tuple(range(idx[0], idx[0] + n)):
            if idx[0] == 0 and n == bt.cols:
                return b
            return f"{paren(b)}[{idx[0]}:{idx[0] + n}]"  # a view
        return f"{paren(b)}[{list(idx)!r}]"

    def expr_MatrixSwizzle(self, e):
        b = self.expr(e.base)
        els = tuple(e.elements)
        if len(els) == 1:
            return f"{paren(b)}[{els[0][0]}, {els[0][1]}]"
        return f"_rt.mswz({b}, {els!r})"

    def expr_Member(self, e):
        return f"{paren(self.expr(e.base))}.{self.gen.namer.member(e.field.name)}"

    def expr_Index(self, e):
        bt = e.base.type
        cv = self.const_value(e.index)
        lit = isinstance(cv, int) and not isinstance(cv, bool)
        if isinstance(bt, ArrayType):
            if self._uniform_array(e.base):
                b = self.name_of(e.base.var)
                if lit:
                    return f"{b}[{max(0, min(cv, bt.size - 1))}]"
                if not self.varying(e.index):
                    return f"{b}[_rt.ci({self.expr(e.index)}, {bt.size})]"
                return f"_rt.uindex({b}, {self.expr(e.index)})"
            b = self.expr(e.base)
            if lit:
                return f"{paren(b)}[{max(0, min(cv, bt.size - 1))}]"
            i = self.expr(e.index)
            if not self.varying(e.index):
                return f"{paren(b)}[_rt.ci({i}, {bt.size})]"  # a uniform index into a local array
            return f"_rt.gather({b}, {i}, {self.gen.desc(bt.elem)})"
        b = self.expr(e.base)
        if lit:
            return f"{paren(b)}[{cv}]"  # a component, or a matrix row
        return f"_rt.vindex({b}, {self.expr(e.index)})"

    def expr_Unary(self, e):
        x = self.expr(e.operand)
        if e.op == "-":
            return f"-{paren(x)}"
        if e.op == "+":
            return x
        if e.op == "!":
            return f"np.logical_not({x})"
        return f"_rt.bitwise_not({x})"

    def operand(self, e):
        """A binary operand: a splat stays the scalar, which broadcasts (no copy) against the other operand."""
        if isinstance(e, N.Convert) and e.kind == "splat":
            inner = self.expr(e.expr)
            inner_t = e.expr.type
            if isinstance(inner_t, NumericType) and inner_t.base != e.type.base:
                inner = self.convert_base(inner, inner_t.base, e.type.base)
            return inner  # a scalar broadcasts against (components..., lanes) as it is
        cv = self.const_value(e) if isinstance(e, (N.Construct, N.Convert)) else None
        if isinstance(cv, tuple) and isinstance(e.type, NumericType):
            return self.const_array(cv, e.type)
        return self.expr(e)

    def binop(self, op, a, b, base, t, e):
        is_float = base in ("half", "float", "double")
        if op == "/":
            if not is_float:
                return f"_rt.idiv({a}, {b})"
            if self._pyconst(a) and self._pyconst(b):
                return f"_rt.fdiv({a}, {b}, _dt)"
            return self.nan_checked(f"{paren(a)} / {paren(b)}", e)
        if op == "%":
            return self.nan_checked(f"_rt.fmod({a}, {b})", e) if is_float else f"_rt.imod({a}, {b})"
        if op == "&&":
            return f"{paren(a)} & {paren(b)}"
        if op == "||":
            return f"{paren(a)} | {paren(b)}"
        if op in ("+", "-", "*"):
            return self.nan_checked(f"{paren(a)} {op} {paren(b)}", e)
        if op in ("&", "|", "^", "<<", ">>"):
            return f"_rt.bitwise({op!r}, {a}, {b})"  # on the whole numbers the float-held ints carry
        return f"{paren(a)} {op} {paren(b)}"

    @staticmethod
    def _pyconst(s):
        return re.fullmatch(r"\(?-?[\d.e+\-]+\)?|True|False", s) is not None

    def expr_Binary(self, e):
        if e.op == ",":
            self.expr_stmt(e.left)
            return self.expr(e.right)
        base = e.left.type.base if isinstance(e.left.type, NumericType) else "float"
        return self.binop(e.op, self.operand(e.left), self.operand(e.right), base, e.type, e)

    def expr_Ternary(self, e):
        effects = N.changes_state(e.then) or N.changes_state(e.otherwise)
        # branches that change state: SM 2/3 runs the condition, then both branches, in order; each value is bound
        # before the next part's statements run (a Python `x if c else y` would also skip a call in the other one)
        c, a, b = (self.value_now(self.expr(x)) if effects else self.expr(x) for x in (e.cond, e.then, e.otherwise))
        if isinstance(e.cond.type, NumericType) and e.cond.type.is_scalar:
            if not self.varying(e.cond):
                return f"({a} if {c} else {b})"
            if not isinstance(e.type, NumericType):
                return f"_rt.sel(_rt.as_mask({c}), {a}, {b}, {self.gen.desc(e.type)})"
        return f"_rt.select({c}, {a}, {b})"

    def expr_Assign(self, e):
        self.assign(e)
        return self.value_now(self.expr(e.target))  # `(g += 1)` is g's value now, not after a later write to g

    def value_now(self, text: str) -> str:
        """`text` evaluated here, bound to a temporary: what statements emitted after it do cannot change it
        (stores rebind names, so no copy is needed)."""
        if self._pyconst(text):
            return text
        tmp = self.new_tmp()
        self.emit(f"{tmp} = {text}")
        return tmp

    def expr_IncDec(self, e):
        return self.incdec(e, want_value=True)

    def expr_Construct(self, e):
        t = e.type
        cv = self.const_value(e)
        if isinstance(cv, tuple):
            return self.const_array(cv, t)
        parts = []
        for a in e.args:
            parts.append(f"({self.expr(a)}, {rank(a.type)})")
        dt = self.gen.np_dtype(t.base)
        if t.is_matrix:
            return f"_rt.mat({dt}, {t.rows}, {t.cols}, {', '.join(parts)})"
        return f"_rt.vec({dt}, {', '.join(parts)})"

    def convert_base(self, x, frm, to):
        floats = ("half", "float", "double")
        if frm == to or (frm in floats and to in floats):
            return x
        if to == "bool":
            return f"_rt.to_bool({x})"
        if to in ("int", "uint"):
            return f"_rt.to_int({x}, _dt)" if frm in floats else f"_rt.to_float({x}, _dt)"
        return f"_rt.to_float({x}, _dt)"

    def expr_Convert(self, e):
        frm, to = e.expr.type, e.type
        cv = self.const_value(e)
        if cv is not None and isinstance(to, NumericType):
            if isinstance(cv, tuple) or not to.is_scalar:
                if not isinstance(cv, tuple):
                    cv = (cv,) * to.components
                return self.const_array(cv, to)
            return self.literal(cv, to)
        x = self.expr(e.expr)
        if e.kind == "base":
            return self.convert_base(x, frm.base, to.base)
        if e.kind == "splat":
            if isinstance(frm, NumericType) and frm.base != to.base:
                x = self.convert_base(x, frm.base, to.base)
            return f"_rt.splat({x}, {comp_shape(to)!r})"
        if e.kind == "truncate":
            if to.is_scalar:
                return f"{paren(x)}[0, 0]" if frm.is_matrix else f"{paren(x)}[0]"
            if to.is_vector:
                return f"{paren(x)}[:{to.cols}]"
            return f"{paren(x)}[:{to.rows}, :{to.cols}]"
        if e.kind == "cast":
            if isinstance(to, NumericType) and isinstance(frm, NumericType):
                x2 = self.convert_base(x, frm.base, to.base)
                return f"_rt.reshape_comp({x2}, {rank(frm)}, {comp_shape(to)!r})"
            if isinstance(to, StructType):
                return self._struct_fill(to, x, frm.base if isinstance(frm, NumericType) else "float")
        raise error(E_UNSUPPORTED, f"conversion from '{frm}' to '{to}' is not supported", e.span)

    def _struct_fill(self, t, x, frm_base):
        """`(S)x` of a scalar x: every numeric component of the struct (arrays' elements included) is x,
        converted to the component's base."""
        if isinstance(t, NumericType):
            v = self.convert_base(x, frm_base, t.base)
            return f"_rt.splat({v}, {comp_shape(t)!r})" if comp_shape(t) else v
        if isinstance(t, ArrayType):
            return "[" + ", ".join(self._struct_fill(t.elem, x, frm_base) for _ in range(t.size)) + "]"
        if isinstance(t, StructType):
            parts = [self._struct_fill(f.type, x, frm_base) for f in t.fields]
            return f"{self.gen.struct_name(t)}({', '.join(parts)})"
        return self.gen.zero(t)

    def expr_InitList(self, e):
        elems = list(e.elems)
        pos = [0]

        def build(t):
            if isinstance(t, ArrayType):
                return "[" + ", ".join(build(t.elem) for _ in range(max(t.size, 1))) + "]"
            if isinstance(t, StructType):
                return f"{self.gen.struct_name(t)}({', '.join(build(f.type) for f in t.fields)})"
            if isinstance(t, NumericType):
                k = t.components
                items = elems[pos[0]:pos[0] + k]
                pos[0] += k
                if t.is_scalar:
                    return self.expr(items[0])
                vals = [self.const_value(x) for x in items]
                if all(v is not None and not isinstance(v, tuple) for v in vals):
                    return self.const_array(tuple(vals), t)
                parts = ", ".join(f"({self.expr(x)}, 0)" for x in items)
                dt = self.gen.np_dtype(t.base)
                if t.is_matrix:
                    return f"_rt.mat({dt}, {t.rows}, {t.cols}, {parts})"
                return f"_rt.vec({dt}, {parts})"
            pos[0] += 1  # a texture or sampler leaf: one element of the flattened list
            return self.expr(elems[pos[0] - 1])

        return build(e.type)

