"""User functions in generated NumPy code: their definitions and calls, argument passing and out parameters.

A function returns its value, followed by its out/inout parameters' values when it has any; a function that
may discard (varying.discarding_functions) takes the caller's lane mask as a last argument `_m`.
"""
from __future__ import annotations

from ...ir import nodes as N
from ...ir.types import NumericType


class CallWriter:
    """The function writer's definitions and calls of user functions (a mixin of program.NumpyFunctionWriter)."""

    def generate_function(self, ind):
        """The lines of this writer's function as a nested `def` of `_run`, indented by `ind`."""
        fn = self.fn
        gen = self.gen
        params = [self.name_of(p) for p in fn.params]  # an entry's uniform parameters: named in the module scope
        if self.masked_callee:
            params.append("_m")
            self.frames[0].base = "_live"
            self.uses_live = True
        fname = gen.namer.names[id(fn)]
        self.emit(f"def {fname}({', '.join(params)}):")
        self.depth += 1
        self.emit(f'"""{fn.signature}"""')
        writes = [gen.namer.names[g] for g in gen.written_globals.get(id(fn), ()) if g in gen.namer.names]
        if writes:
            self.emit(f"nonlocal {', '.join(sorted(writes))}")
        header_at = len(self.lines)
        for p in fn.params:
            if p.direction == "out":
                self.emit(f"{self.name_of(p)} = {gen.zero(p.type)}")
        self.refresh_mask()
        last = fn.body.stmts[-1] if fn.body.stmts else None
        self.final_return = last if isinstance(last, N.Return) else None
        self.block(fn.body)
        if not isinstance(last, N.Return):  # falls off the end
            self.emit(f"return {self.ret_tuple('_ret' if self.uses_ret else 'None')}")
        self.lines[header_at:header_at] = self.function_state_lines()
        self.depth -= 1
        out = [ind + ln for ln in self.lines]
        out.append("")
        return out

    def function_state_lines(self):
        """What the body turned out to need at its start: the live-lane mask, the return value of masked returns."""
        init = []
        if self.uses_live:
            init.append("    " * self.depth + ("_live = _m" if self.masked_callee else "_live = _rt.ones(_n)"))
        if self.uses_ret and str(self.fn.return_type) != "void":
            init.append("    " * self.depth + f"_ret = {self.gen.zero(self.fn.return_type)}")
        elif self.uses_ret:
            init.append("    " * self.depth + "_ret = None")
        return init

    def ret_tuple(self, value):
        """What a return statement returns: the value, then the out parameters' values."""
        if not self.out_params:
            return value
        return ", ".join([value] + [self.name_of(p) for p in self.out_params])

    def expr_Call(self, e):
        fn = e.function
        args = []
        for a, p in zip(e.args, fn.params):
            if a is None:
                args.append(self.gen.zero(p.type))
            elif p.direction == "in" and isinstance(p.type, NumericType) and not self.varying(a):
                # a literal or uniform becomes an array, so the callee's component indexing (x[0],
                # swizzles) works on it as on a per-lane value
                args.append(f"np.asarray({self.expr(a)}, {self.gen.np_dtype(p.type.base)})")
            else:  # an in argument is copied (value semantics); out/inout ones are the l-values written back
                args.append(self.value_copy(a) if p.direction == "in" else self.expr(a))
        if id(fn) in self.gen.discarders:
            args.append(self.mask if self.mask is not None else "_rt.ones(_n)")
        call = f"{self.gen.namer.names[id(fn)]}({', '.join(args)})"
        outs = [(a, p) for a, p in zip(e.args, fn.params) if p.direction != "in"]
        if not outs:
            return self.nan_checked(call, e)
        r = self.new_tmp("_r")
        self.emit(f"{r} = {call}")
        for k, (a, p) in enumerate(outs, start=1):
            self.store(a, f"{r}[{k}]", self.mask)
        return f"{r}[0]"
