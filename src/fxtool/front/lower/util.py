"""Type predicates and parse-tree helpers that several of the lowerer's seam modules share."""
from __future__ import annotations

from ...ir.types import VOID, ArrayType, NumericType, StructType, Type
from ..lalr import Token, Tree


def same_type(a: Type, b: Type) -> bool:
    """Types that convert without a conversion node (a struct only to itself)."""
    if a is b:
        return True
    if isinstance(a, StructType) or isinstance(b, StructType):
        return False
    return a == b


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


def is_aggregate(t: Type) -> bool:
    """A struct or an array (what flattening casts and constructors split into components)."""
    return isinstance(t, (StructType, ArrayType))


def flat_numeric(t: Type) -> bool:
    """A type made only of numeric leaves (what fxc's flattening casts accept)."""
    return all(isinstance(lt, NumericType) for lt in leaf_types(t))


def is_void(t: Type) -> bool:
    return t is VOID


def type_token(struct_def: Tree) -> Token:
    """A TYPE_NAME token naming the struct a `struct S { ... }` definition declares."""
    name = struct_def.children[0]
    return Token("TYPE_NAME", str(name), name.start_pos, name.line, name.column, name.end_line, name.end_column,
                 name.end_pos)
