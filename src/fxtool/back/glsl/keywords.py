"""GLSL reserved words and built-in names per target: HLSL identifiers in these sets are renamed (naga's keywords.rs)."""
from __future__ import annotations

# Keywords and reserved words of GLSL 1.10 / GLSL ES 1.00 (reserved words are errors in every version).
_BASE = """attribute const uniform varying break continue do for while if else in out inout float int void bool
true false lowp mediump highp precision invariant discard return mat2 mat3 mat4 vec2 vec3 vec4 ivec2 ivec3 ivec4
bvec2 bvec3 bvec4 sampler1D sampler2D sampler3D samplerCube sampler1DShadow sampler2DShadow struct asm class union
enum typedef template this packed goto switch default inline noinline volatile public static extern external
interface long short double half fixed unsigned input output hvec2 hvec3 hvec4 dvec2 dvec3 dvec4 fvec2 fvec3 fvec4
sampler2DRect sampler3DRect sampler2DRectShadow sizeof cast namespace using superp main""".split()
# Added (as keywords or reserved) by GLSL 1.20 and 1.30+ / ES 3.00; reserved everywhere to keep names stable.
_LATER = """mat2x2 mat2x3 mat2x4 mat3x2 mat3x3 mat3x4 mat4x2 mat4x3 mat4x4 centroid flat smooth noperspective
uint uvec2 uvec3 uvec4 case isampler1D isampler2D isampler3D isamplerCube usampler1D usampler2D usampler3D
usamplerCube sampler1DArray sampler2DArray isampler2DArray usampler2DArray samplerCubeShadow sampler2DArrayShadow
layout patch sample subroutine common partition active filter image1D image2D image3D imageCube resource
coherent restrict readonly writeonly buffer shared atomic_uint precise samplerBuffer isamplerBuffer usamplerBuffer
sampler2DMS isampler2DMS usampler2DMS dmat2 dmat3 dmat4 iimage2D uimage2D""".split()
# Built-in functions of any target: a user name equal to one would hide the built-in.
_FUNCTIONS = """radians degrees sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh pow exp log exp2 log2
sqrt inversesqrt abs sign floor trunc round roundEven ceil fract mod modf min max clamp mix step smoothstep isnan
isinf floatBitsToInt floatBitsToUint intBitsToFloat uintBitsToFloat fma frexp ldexp length distance dot cross
normalize ftransform faceforward reflect refract matrixCompMult outerProduct transpose determinant inverse
lessThan lessThanEqual greaterThan greaterThanEqual equal notEqual any all not texture textureProj textureLod
textureOffset textureGrad textureSize texelFetch texture1D texture2D texture3D textureCube texture1DProj
texture2DProj texture3DProj texture1DLod texture2DLod texture3DLod textureCubeLod texture2DProjLod shadow2D
shadow1D dFdx dFdy fwidth noise1 noise2 noise3 noise4 emit EmitVertex EndPrimitive barrier packHalf2x16
unpackHalf2x16""".split()

_ALL = frozenset(_BASE) | frozenset(_LATER) | frozenset(_FUNCTIONS)

# Per target; every target uses the union so that a name means the same GLSL identifier on all targets.
RESERVED = {t: _ALL for t in ("110", "120", "330", "100es", "300es")}


def is_reserved(name: str, target: str) -> bool:
    """True when `name` cannot be used as a GLSL identifier on `target` (keyword, built-in, gl_/__ names)."""
    return name in RESERVED[target] or name.startswith("gl_") or "__" in name
