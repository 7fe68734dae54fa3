"""Arrays of arrays as one flat GLSL array: GLSL before 4.30 (and ES before 3.10) has no `float a[2][3]`.

`float a[2][3]` is declared `float a[6]`, element [i][j] at i * 3 + j (HLSL's order, the initializer's); a sub-array
read as a value (`a[i]` passed to a `float[3]` parameter) is built from its elements."""
from __future__ import annotations

from ...ir import nodes as N
from ...ir.types import ArrayType, Type


def leaf_type(t: Type) -> Type:
    """The element type of the innermost array (`float4[2][3]` -> float4)."""
    while isinstance(t, ArrayType):
        t = t.elem
    return t


def leaf_count(t: Type) -> int:
    """How many leaves an array holds (`float[2][3]` -> 6; 1 for a non-array)."""
    n = 1
    while isinstance(t, ArrayType):
        n, t = n * t.size, t.elem
    return n


def is_sub_array(e: N.Expr) -> bool:
    """`a[i]` of an array of arrays: an array-typed element of an array."""
    return isinstance(e, N.Index) and isinstance(e.type, ArrayType) and isinstance(e.base.type, ArrayType)


def flat_sum(terms: list) -> str:
    """The text of a flat index from int and text terms (the ints folded into one)."""
    const = sum(t for t in terms if isinstance(t, int))
    texts = [t for t in terms if not isinstance(t, int)]
    if const or not texts:
        texts.append(str(const))
    return " + ".join(texts)


def scaled(index_text: str, stride: int):
    """index * stride as a term of flat_sum (an int where the index is a literal)."""
    if index_text.lstrip("-").isdigit():
        return int(index_text) * stride
    return index_text if stride == 1 else f"{index_text} * {stride}"
