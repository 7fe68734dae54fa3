"""GLSL targets (110, 120, 330, 100es, 300es) and the table of language features each one has."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Target:
    name: str
    version: int
    es: bool

    @property
    def directive(self) -> str:
        return f"#version {self.version}" + (" es" if self.es and self.version >= 300 else "")

    @property
    def modern(self) -> bool:
        """in/out storage, texture() overloads, uint, bit operations, trunc/round/isnan (GLSL 1.30+, ES 3.00)."""
        return self.version >= 130 if not self.es else self.version >= 300

    @property
    def layout_locations(self) -> bool:
        return self.version >= 330 if not self.es else self.version >= 300

    @property
    def non_square(self) -> bool:
        """Non-square matrices and matrix-from-matrix constructors (GLSL 1.20, ES 3.00)."""
        return self.version >= 120 if not self.es else self.version >= 300

    @property
    def array_constructors(self) -> bool:
        return self.non_square

    @property
    def array_returns(self) -> bool:
        """Functions that return an array or a struct holding one (GLSL 1.20, ES 3.00)."""
        return self.version >= 120

    @property
    def array_out_params(self) -> bool:
        """Arrays as out/inout function parameters (GLSL 1.20, every ES)."""
        return self.es or self.version >= 120

    @property
    def transpose(self) -> bool:
        return self.non_square

    @property
    def determinant(self) -> bool:
        return self.version >= 150 if not self.es else self.version >= 300

    @property
    def uniform_initializers(self) -> bool:
        return not self.es and self.version >= 120

    @property
    def texture_1d(self) -> bool:
        return not self.es

    @property
    def texture_3d(self) -> bool:
        return not self.es or self.version >= 300

    @property
    def fragment_lod(self) -> bool:
        """textureLod / textureGrad in a fragment shader without an extension."""
        return self.modern

    @property
    def mrt(self) -> bool:
        return not self.es or self.version >= 300

    @property
    def frag_depth(self) -> bool:
        return not self.es or self.version >= 300

    @property
    def hyperbolic(self) -> bool:
        return self.modern


TARGETS = {
    "110": Target("110", 110, False),
    "120": Target("120", 120, False),
    "330": Target("330", 330, False),
    "100es": Target("100es", 100, True),
    "300es": Target("300es", 300, True),
}
TARGET_NAMES = tuple(TARGETS)
