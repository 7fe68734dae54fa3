"""Signatures and one line of documentation for the SM 2/3 intrinsics (ir.intrinsics.NAMES), for hover and help."""
from __future__ import annotations

# name -> (overload signatures, one line of documentation); T is float, floatN or floatNxM, component-wise
_T1 = ("T {n}(T x)",)
DOCS = {
    "abs": (_T1, "Absolute value of each component."),
    "acos": (_T1, "Arccosine of each component, in [0, pi]; x must be in [-1, 1]."),
    "all": (("bool all(T x)",), "True when every component of x is non-zero."),
    "any": (("bool any(T x)",), "True when some component of x is non-zero."),
    "asin": (_T1, "Arcsine of each component, in [-pi/2, pi/2]; x must be in [-1, 1]."),
    "atan": (_T1, "Arctangent of each component, in [-pi/2, pi/2]."),
    "atan2": (("T atan2(T y, T x)",), "Arctangent of y/x using both signs for the quadrant, in [-pi, pi]."),
    "ceil": (_T1, "Smallest integer not less than each component."),
    "clamp": (("T clamp(T x, T min, T max)",), "x limited to [min, max], per component."),
    "clip": (("void clip(T x)",), "Discards the pixel when any component of x is negative."),
    "cos": (_T1, "Cosine of each component (radians)."),
    "cosh": (_T1, "Hyperbolic cosine of each component."),
    "cross": (("float3 cross(float3 a, float3 b)",), "Cross product of two 3-vectors."),
    "D3DCOLORtoUBYTE4": (("int4 D3DCOLORtoUBYTE4(float4 x)",), "Swizzles and scales a D3DCOLOR to a UBYTE4."),
    "ddx": (_T1, "Screen-space partial derivative of x along x (pixel shaders)."),
    "ddy": (_T1, "Screen-space partial derivative of x along y (pixel shaders)."),
    "degrees": (_T1, "Radians to degrees."),
    "determinant": (("float determinant(floatNxN m)",), "Determinant of a square matrix."),
    "distance": (("float distance(floatN a, floatN b)",), "Euclidean distance between two points."),
    "dot": (("float dot(floatN a, floatN b)",), "Dot product of two vectors."),
    "dst": (("float4 dst(float4 a, float4 b)",), "Distance vector (as the dst assembly instruction)."),
    "exp": (_T1, "Base-e exponential of each component."),
    "exp2": (_T1, "Base-2 exponential of each component."),
    "faceforward": (("floatN faceforward(floatN n, floatN i, floatN ng)",),
                    "-n * sign(dot(i, ng)): n facing the viewer."),
    "floor": (_T1, "Largest integer not greater than each component."),
    "fmod": (("T fmod(T x, T y)",), "Floating-point remainder of x/y, with the sign of x."),
    "frac": (_T1, "Fractional part of each component (x - floor(x))."),
    "frexp": (("T frexp(T x, out T exp)",), "Mantissa of x in [0.5, 1), the exponent written to exp."),
    "fwidth": (_T1, "abs(ddx(x)) + abs(ddy(x))."),
    "isfinite": (("bool isfinite(T x)",), "Per component: x is neither infinite nor NaN."),
    "isinf": (("bool isinf(T x)",), "Per component: x is infinite."),
    "isnan": (("bool isnan(T x)",), "Per component: x is NaN."),
    "ldexp": (("T ldexp(T x, T exp)",), "x * 2^exp."),
    "length": (("float length(floatN v)",), "Euclidean length of a vector."),
    "lerp": (("T lerp(T a, T b, T s)",), "Linear interpolation a + s * (b - a)."),
    "lit": (("float4 lit(float n_dot_l, float n_dot_h, float m)",),
            "Ambient, diffuse and specular lighting coefficients."),
    "log": (_T1, "Natural logarithm of each component; x must be positive."),
    "log10": (_T1, "Base-10 logarithm of each component; x must be positive."),
    "log2": (_T1, "Base-2 logarithm of each component; x must be positive."),
    "mad": (("T mad(T a, T b, T c)",), "a * b + c."),
    "fma": (("T fma(T a, T b, T c)",), "a * b + c, fused (doubles)."),
    "max": (("T max(T a, T b)",), "Larger of a and b, per component."),
    "min": (("T min(T a, T b)",), "Smaller of a and b, per component."),
    "modf": (("T modf(T x, out T ip)",), "Fractional part of x, the integer part written to ip."),
    "mul": (("floatM mul(floatN v, floatNxM m)", "floatN mul(floatNxM m, floatM v)",
             "floatNxK mul(floatNxM a, floatMxK b)"),
            "Matrix product: row vector times matrix, matrix times column vector, or matrix times matrix."),
    "noise": (("float noise(floatN x)",), "Perlin noise (texture shaders only)."),
    "normalize": (("floatN normalize(floatN v)",), "v / length(v); undefined for a zero vector."),
    "pow": (("T pow(T x, T y)",), "x to the power y; x must be non-negative (NaN otherwise on most hardware)."),
    "radians": (_T1, "Degrees to radians."),
    "rcp": (_T1, "Reciprocal 1/x of each component."),
    "reflect": (("floatN reflect(floatN i, floatN n)",), "Reflection of the incident vector i about the normal n."),
    "refract": (("floatN refract(floatN i, floatN n, float eta)",), "Refraction of i through n with index ratio eta."),
    "round": (_T1, "Each component rounded to the nearest integer."),
    "rsqrt": (_T1, "1 / sqrt(x) of each component; x must be positive."),
    "saturate": (_T1, "x clamped to [0, 1], per component."),
    "sign": (("int sign(T x)",), "-1, 0 or 1 by the sign of each component."),
    "sin": (_T1, "Sine of each component (radians)."),
    "sincos": (("void sincos(T x, out T s, out T c)",), "Sine and cosine of x at once."),
    "sinh": (_T1, "Hyperbolic sine of each component."),
    "smoothstep": (("T smoothstep(T min, T max, T x)",), "Hermite interpolation 0..1 as x goes from min to max."),
    "sqrt": (_T1, "Square root of each component; x must be non-negative."),
    "step": (("T step(T y, T x)",), "1 where x >= y, else 0, per component."),
    "tan": (_T1, "Tangent of each component (radians)."),
    "tanh": (_T1, "Hyperbolic tangent of each component."),
    "transpose": (("floatMxN transpose(floatNxM m)",), "Transposed matrix."),
    "trunc": (_T1, "Each component with its fraction dropped (towards zero)."),
    "asfloat": (("float asfloat(T x)",), "The bits of x read as float."),
    "asint": (("int asint(T x)",), "The bits of x read as int."),
    "asuint": (("uint asuint(T x)",), "The bits of x read as uint."),
}
for _d, _c in (("1D", "float"), ("2D", "float2"), ("3D", "float3"), ("CUBE", "float3")):
    _s = f"sampler{_d}" if _d != "CUBE" else "samplerCUBE"
    DOCS[f"tex{_d}"] = ((f"float4 tex{_d}({_s} s, {_c} t)",), f"Samples a {_d} texture at t.")
    DOCS[f"tex{_d}lod"] = ((f"float4 tex{_d}lod({_s} s, float4 t)",), "Samples at mip level t.w (vs_3_0, ps_3_0).")
    DOCS[f"tex{_d}bias"] = ((f"float4 tex{_d}bias({_s} s, float4 t)",), "Samples with the mip level biased by t.w.")
    DOCS[f"tex{_d}proj"] = ((f"float4 tex{_d}proj({_s} s, float4 t)",), "Samples at t divided by t.w (projective).")
    DOCS[f"tex{_d}grad"] = ((f"float4 tex{_d}grad({_s} s, {_c} t, {_c} ddx, {_c} ddy)",),
                            "Samples with explicit gradients for the mip level.")
for _n in ("ddx_coarse", "ddx_fine", "ddy_coarse", "ddy_fine"):
    DOCS[_n] = (_T1, f"{_n.split('_')[0]} at {_n.split('_')[1]} precision.")


def signatures(name: str) -> list:
    """The overload signatures of an intrinsic, as text."""
    sigs, _ = DOCS.get(name, (("{n}(...)",), ""))
    return [s.replace("{n}", name) for s in sigs]


def doc(name: str) -> str:
    return DOCS.get(name, ((), ""))[1]
