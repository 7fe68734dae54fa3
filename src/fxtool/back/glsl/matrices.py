"""Non-square matrices on GLSL targets without matCxR (110, 100es): their padded and column forms, and helpers.

The helper functions multiply, build and transpose them (docs/design.md, "Non-square matrices on 110/100es").

Values (locals, parameters, struct fields, temporaries) are a square `matN`, N = max(R, C), that holds the
transpose as on the other targets (GLSL column i = HLSL row i) in its top-left corner; the rest is padding that
no helper reads, so a component-wise operation may leave anything there. A 1x1 matrix (mul(float1x3, float3x1);
GLSL has no mat1) is a `float` on every target: its row 0 and element [0][0] are the value itself (mat, row, elem).
A uniform is uploaded in the column form: C `vecR` per matrix, HLSL column j as vector j, like D3D9's default
column_major register packing.
"""
from __future__ import annotations


SWZ = "xyzw"


def side(rows: int, cols: int) -> int:
    return max(rows, cols)


def vec(n: int) -> str:
    return "float" if n == 1 else f"vec{n}"


def mat(n: int) -> str:
    """The GLSL type of a square (or padded) n x n matrix value: a float for n = 1."""
    return "float" if n == 1 else f"mat{n}"


def row(text: str, i: int, n: int) -> str:
    """GLSL column i (HLSL row i) of a matrix value of side n."""
    return text if n == 1 else f"{text}[{i}]"


def elem(text: str, i: int, j: int, n: int) -> str:
    """Element [i][j] (HLSL row i, column j) of a matrix value of side n."""
    return text if n == 1 else f"{text}[{i}][{j}]"


def comp(text: str, i: int, n: int) -> str:
    """Component i of a vector of n components (a float when n is 1: GLSL 330 swizzles no scalar)."""
    return text if n == 1 else f"{text}.{SWZ[i]}"


def head(text: str, n: int, width: int) -> str:
    """The first n components of a vector of `width` components."""
    return text if n == width else f"{text}.{SWZ[:n]}"


def from_rows(rows: list, r: int, c: int) -> str:
    """The GLSL value of an HLSL r x c matrix from its rows (each a vecC text, used once)."""
    n = side(r, c)
    if n == 1:
        return rows[0]
    cols = [text if c == n else f"vec{n}({text}, {', '.join(['0.0'] * (n - c))})" for text in rows]
    cols += [f"vec{n}(0.0)"] * (n - r)
    return f"mat{n}({', '.join(cols)})"


# --------------------------------------------------------------------------- helper functions (name, source)
def load(r: int, c: int):
    """The padded value of a uniform matrix from its C columns."""
    name = f"fx_mat{r}x{c}"
    params = ", ".join(f"{vec(r)} c{j}" for j in range(c))
    rows = [f"{vec(c)}({', '.join(comp(f'c{j}', i, r) for j in range(c))})" for i in range(r)]
    return name, f"mat{side(r, c)} {name}({params}) {{ return {from_rows(rows, r, c)}; }}"


def mul_vector_matrix(r: int, c: int, columns: bool):
    """mul(v, M), v a row vector of r components: sum_i v[i] M[i] (padded M) or dot(v, column j) (columns)."""
    name = f"fx_mul_v_{r}x{c}"
    if columns:
        params = ", ".join(f"{vec(r)} c{j}" for j in range(c))
        body = f"{vec(c)}({', '.join(f'dot(v, c{j})' for j in range(c))})"
        return name, f"{vec(c)} {name}({vec(r)} v, {params}) {{ return {body}; }}"
    n = side(r, c)
    body = " + ".join(f"{comp('v', i, r)} * {head(f'm[{i}]', c, n)}" for i in range(r))
    return name, f"{vec(c)} {name}({vec(r)} v, mat{n} m) {{ return {body}; }}"


def mul_matrix_vector(r: int, c: int, columns: bool):
    """mul(M, v), v a column vector of c components: result[i] = dot(M[i], v)."""
    name = f"fx_mul_{r}x{c}_v"
    if columns:
        params = ", ".join(f"{vec(r)} c{j}" for j in range(c))
        body = " + ".join(f"c{j} * {comp('v', j, c)}" for j in range(c))
        return name, f"{vec(r)} {name}({params}, {vec(c)} v) {{ return {body}; }}"
    n = side(r, c)
    dots = [f"dot({head(f'm[{i}]', c, n)}, v)" for i in range(r)]
    body = f"{vec(r)}({', '.join(dots)})"
    return name, f"{vec(r)} {name}(mat{n} m, {vec(c)} v) {{ return {body}; }}"


def mul_matrix_matrix(r: int, k: int, c: int):
    """mul(A, B), A r x k, B k x c (either may be square): row i of the result is sum_k A[i][k] B[k]."""
    name = f"fx_mul_{r}x{k}_{k}x{c}"
    na, nb = side(r, k), side(k, c)
    rows = [" + ".join(f"{elem('a', i, j, na)} * {head(row('b', j, nb), c, nb)}" for j in range(k))
            for i in range(r)]
    return name, f"{mat(side(r, c))} {name}({mat(na)} a, {mat(nb)} b) {{ return {from_rows(rows, r, c)}; }}"


def transpose(r: int, c: int):
    """transpose(M), M r x c padded: row j of the result is column j of M."""
    name = f"fx_transpose_{r}x{c}"
    n = side(r, c)
    rows = [f"{vec(r)}({', '.join(f'm[{i}][{j}]' for i in range(r))})" for j in range(c)]
    return name, f"mat{n} {name}(mat{n} m) {{ return {from_rows(rows, c, r)}; }}"
