"""Lowering of intrinsic calls: the overload ir/intrinsics.py resolves, with arguments converted or checked."""
from __future__ import annotations

from ...diagnostics import Span
from ...ir import intrinsics
from ...ir import nodes as N
from ...ir.types import SamplerType
from ...codes import E_ARGS, E_NO_OVERLOAD, E_TYPE
from .util import same_type


class IntrinsicLowering:
    """Intrinsic calls (`mul`, `tex2D`, `sincos`, ...), as ir/intrinsics.py types them."""

    def call_intrinsic(self, name: str, args: list, sp: Span) -> N.Expr:
        """A call of the intrinsic `name` with lowered arguments (none of type ERROR)."""
        try:
            params, result, outs = intrinsics.resolve(name, [a.type for a in args])
        except intrinsics.ArgumentCount as err:
            self.error(E_ARGS, str(err), sp)
            return self.bad(sp)
        except LookupError as err:
            self.error(E_NO_OVERLOAD, f"no matching overload for '{name}': {err}", sp)
            return self.bad(sp, *args)
        plain = isinstance(args[0], N.VarRef) and args[0].type == SamplerType("sampler")
        if name in intrinsics.TEXTURE_FUNCS and plain:
            # a plain `sampler` takes its dimension from its lookups, which must agree (fxc binds one texture type)
            dim = intrinsics.TEXTURE_FUNCS[name][0]
            first = self.sampler_dims.setdefault(id(args[0].var), (dim, name))
            if first[0] != dim:
                self.error(E_TYPE, f"sampler '{args[0].var.name}' is read by '{name}' and by '{first[1]}'", sp)
                return self.bad(sp, *args)
        conv = []
        for i, (a, p) in enumerate(zip(args, params)):
            if i in outs:
                a = self.cast_target(a)
                self.check_lvalue(a)
                if not same_type(a.type, p):
                    self.error(E_TYPE, f"out argument {i + 1} of '{name}' must be '{p}', not '{a.type}'", a.span)
                conv.append(a)
            else:
                conv.append(self.convert(a, p, quiet_truncate=name == "mul"))
        if name in ("transpose", "determinant") and params[0].is_scalar:
            return conv[0]  # of a scalar (fxc: a 1x1 matrix): the value itself
        return N.IntrinsicCall(result, sp, name, conv)
