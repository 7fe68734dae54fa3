"""Intrinsic translation table (HLSL SM 2/3 name → NumPy or runtime spelling); the rest are generator methods."""
from __future__ import annotations

# Same meaning, NumPy/runtime spelling (`_rt` is fxtool.back.numpy.runtime). Arguments pass through unchanged.
# min/max are np.fmin/np.fmax: a NaN operand yields the other operand (D3D10+ IEEE 754-2008 rules).
RENAMED = {
    "sin": "np.sin", "cos": "np.cos", "tan": "np.tan", "asin": "np.arcsin", "acos": "np.arccos", "atan": "np.arctan",
    "sinh": "np.sinh", "cosh": "np.cosh", "tanh": "np.tanh", "exp": "np.exp", "exp2": "np.exp2", "log": "np.log",
    "log2": "np.log2", "log10": "np.log10", "sqrt": "np.sqrt", "floor": "np.floor", "ceil": "np.ceil",
    "trunc": "np.trunc", "abs": "np.abs", "isnan": "np.isnan", "isinf": "np.isinf", "isfinite": "np.isfinite",
    "rsqrt": "_rt.rsqrt", "rcp": "_rt.rcp", "frac": "_rt.frac", "round": "_rt.round_", "saturate": "_rt.saturate",
    "degrees": "_rt.degrees", "radians": "_rt.radians", "sign": "_rt.sign",
    "transpose": "_rt.transpose", "determinant": "_rt.determinant",
    "length": "_rt.length", "normalize": "_rt.normalize", "D3DCOLORtoUBYTE4": "_rt.d3dcolor_to_ubyte4",
    "atan2": "np.arctan2", "pow": "np.power", "fmod": "np.fmod", "step": "_rt.step", "ldexp": "_rt.ldexp",
    "min": "np.fmin", "max": "np.fmax", "dot": "_rt.dot", "distance": "_rt.distance", "cross": "_rt.cross",
    "reflect": "_rt.reflect", "dst": "_rt.dst",
    "lerp": "_rt.lerp", "smoothstep": "_rt.smoothstep", "clamp": "_rt.clamp", "refract": "_rt.refract",
    "faceforward": "_rt.faceforward", "lit": "_rt.lit",
}
# Intrinsics on vectors (the last axis), with how many leading arguments are vectors: HLSL takes scalars there
# too, which run as 1-component vectors.
VECTOR_ARGS = {"dot": 2, "length": 1, "distance": 2, "normalize": 1, "reflect": 2, "refract": 2, "faceforward": 3,
               "cross": 2}
# Screen-space derivatives: differences inside 2x2 pixel quads (runtime.ddx), 0 when the batch is not quads.
DERIVATIVES = {"ddx": "_rt.ddx", "ddx_coarse": "_rt.ddx", "ddx_fine": "_rt.ddx_fine", "ddy": "_rt.ddy",
               "ddy_coarse": "_rt.ddy", "ddy_fine": "_rt.ddy_fine", "fwidth": "_rt.fwidth"}
# Texture lookups (ir.intrinsics.TEXTURE_FUNCS) go to the generator's texture method; everything else has a
# method `intrinsic_<name>` on the function writer.
