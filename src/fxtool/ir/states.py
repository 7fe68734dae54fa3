"""D3D9 effect states: which enum each render, texture-stage and sampler state takes, and the canonical value of
a state as an effect writes it (enum names in any case, with or without their `D3D…_` prefix; flag sums)."""
from __future__ import annotations


# Enum types: canonical spelling (as the D3DX effect documentation writes them) -> D3D9 value.
_ENUMS = {
    "D3DBLEND": ["Zero", "One", "SrcColor", "InvSrcColor", "SrcAlpha", "InvSrcAlpha", "DestAlpha", "InvDestAlpha",
                 "DestColor", "InvDestColor", "SrcAlphaSat", "BothSrcAlpha", "BothInvSrcAlpha", "BlendFactor",
                 "InvBlendFactor", "SrcColor2", "InvSrcColor2"],
    "D3DCMP": ["Never", "Less", "Equal", "LessEqual", "Greater", "NotEqual", "GreaterEqual", "Always"],
    "D3DSTENCILOP": ["Keep", "Zero", "Replace", "IncrSat", "DecrSat", "Invert", "Incr", "Decr"],
    "D3DCULL": ["None", "CW", "CCW"],
    "D3DFILL": ["Point", "Wireframe", "Solid"],
    "D3DSHADE": ["Flat", "Gouraud", "Phong"],
    "D3DBLENDOP": ["Add", "Subtract", "RevSubtract", "Min", "Max"],
    "D3DTADDRESS": ["Wrap", "Mirror", "Clamp", "Border", "MirrorOnce"],
    "D3DFOG": ["None", "Exp", "Exp2", "Linear"],
    "D3DMCS": ["Material", "Color1", "Color2"],
    "D3DLIGHTTYPE": ["Point", "Spot", "Directional"],
    "D3DTOP": ["Disable", "SelectArg1", "SelectArg2", "Modulate", "Modulate2X", "Modulate4X", "Add", "AddSigned",
               "AddSigned2X", "Subtract", "AddSmooth", "BlendDiffuseAlpha", "BlendTextureAlpha", "BlendFactorAlpha",
               "BlendTextureAlphaPM", "BlendCurrentAlpha", "PreModulate", "ModulateAlpha_AddColor",
               "ModulateColor_AddAlpha", "ModulateInvAlpha_AddColor", "ModulateInvColor_AddAlpha", "BumpEnvMap",
               "BumpEnvMapLuminance", "DotProduct3", "MultiplyAdd", "Lerp"],
}
ENUM_VALUES = {t: {n: i + 1 for i, n in enumerate(names)} for t, names in _ENUMS.items()}
ENUM_VALUES["D3DTEXF"] = {"None": 0, "Point": 1, "Linear": 2, "Anisotropic": 3, "PyramidalQuad": 6,
                          "GaussianQuad": 7, "ConvolutionMono": 8}
ENUM_VALUES["D3DZB"] = {"False": 0, "True": 1, "UseW": 2}
ENUM_VALUES["D3DVBF"] = {"Disable": 0, "1Weights": 1, "2Weights": 2, "3Weights": 3, "Tweening": 255, "0Weights": 256}
ENUM_VALUES["D3DTTFF"] = {"Disable": 0, "Count1": 1, "Count2": 2, "Count3": 3, "Count4": 4, "Projected": 256}
# Flag types: their names combine with `|` (or `+`) into an integer.
FLAGS = {
    "D3DCOLORWRITEENABLE": {"Red": 1, "Green": 2, "Blue": 4, "Alpha": 8},
    "D3DTA": {"Diffuse": 0, "Current": 1, "Texture": 2, "TFactor": 3, "Specular": 4, "Temp": 5, "Constant": 6,
              "Complement": 0x10, "AlphaReplicate": 0x20},
    "D3DTSS_TCI": {"PassThru": 0, "CameraSpaceNormal": 0x10000, "CameraSpacePosition": 0x20000,
                   "CameraSpaceReflectionVector": 0x30000, "SphereMap": 0x40000},
}

# State (lower case) -> enum or flag type. States not listed take numbers, booleans or references.
_STATE_TYPES = {
    "zenable": "D3DZB", "fillmode": "D3DFILL", "shademode": "D3DSHADE", "cullmode": "D3DCULL",
    "srcblend": "D3DBLEND", "destblend": "D3DBLEND", "srcblendalpha": "D3DBLEND", "destblendalpha": "D3DBLEND",
    "zfunc": "D3DCMP", "alphafunc": "D3DCMP", "stencilfunc": "D3DCMP", "ccw_stencilfunc": "D3DCMP",
    "stencilfail": "D3DSTENCILOP", "stencilzfail": "D3DSTENCILOP", "stencilpass": "D3DSTENCILOP",
    "ccw_stencilfail": "D3DSTENCILOP", "ccw_stencilzfail": "D3DSTENCILOP", "ccw_stencilpass": "D3DSTENCILOP",
    "blendop": "D3DBLENDOP", "blendopalpha": "D3DBLENDOP", "fogtablemode": "D3DFOG", "fogvertexmode": "D3DFOG",
    "diffusematerialsource": "D3DMCS", "specularmaterialsource": "D3DMCS", "ambientmaterialsource": "D3DMCS",
    "emissivematerialsource": "D3DMCS", "vertexblend": "D3DVBF", "lighttype": "D3DLIGHTTYPE",
    "colorwriteenable": "D3DCOLORWRITEENABLE", "colorwriteenable1": "D3DCOLORWRITEENABLE",
    "colorwriteenable2": "D3DCOLORWRITEENABLE", "colorwriteenable3": "D3DCOLORWRITEENABLE",
    "colorop": "D3DTOP", "alphaop": "D3DTOP", "colorarg0": "D3DTA", "colorarg1": "D3DTA", "colorarg2": "D3DTA",
    "alphaarg0": "D3DTA", "alphaarg1": "D3DTA", "alphaarg2": "D3DTA", "resultarg": "D3DTA",
    "texcoordindex": "D3DTSS_TCI", "texturetransformflags": "D3DTTFF",
    "addressu": "D3DTADDRESS", "addressv": "D3DTADDRESS", "addressw": "D3DTADDRESS",
    "minfilter": "D3DTEXF", "magfilter": "D3DTEXF", "mipfilter": "D3DTEXF",
}
# The prefixes D3D9 headers use for each type's names (D3DTA_TEXTURE, D3DTOP_MODULATE, D3DTEXF_LINEAR...).
_PREFIXES = {"D3DCOLORWRITEENABLE": ("D3DCOLORWRITEENABLE_",), "D3DTADDRESS": ("D3DTADDRESS_", "D3DTADDRESS"),
             "D3DTSS_TCI": ("D3DTSS_TCI_",)}

# Fixed-function states (lower case), by the stage they drive where a pass has no shader for it, and what for.
# A state can drive both stages (fog: per vertex or per pixel; specular: computed by lighting, added after
# texture blending).
_FOG = ("fogenable", "fogcolor", "fogstart", "fogend", "fogdensity")
FIXED_FUNCTION = {
    "vertex": {
        "transforms": ("worldtransform", "viewtransform", "projectiontransform", "vertexblend",
                       "indexedvertexblendenable", "tweenfactor"),
        "lighting": ("lighting", "ambient", "colorvertex", "localviewer", "normalizenormals", "specularenable",
                     "diffusematerialsource", "specularmaterialsource", "ambientmaterialsource",
                     "emissivematerialsource", "materialdiffuse", "materialambient", "materialspecular",
                     "materialemissive", "materialpower", "lightenable", "lighttype", "lightdiffuse",
                     "lightspecular", "lightambient", "lightposition", "lightdirection", "lightrange",
                     "lightfalloff", "lightattenuation0", "lightattenuation1", "lightattenuation2", "lighttheta",
                     "lightphi"),
        "texture_coordinates": ("texcoordindex", "texturetransformflags", "texturetransform"),
        "fog": _FOG + ("fogvertexmode", "rangefogenable"),
        "points": ("pointsize", "pointsize_min", "pointsize_max", "pointscaleenable", "pointscale_a",
                   "pointscale_b", "pointscale_c", "pointspriteenable"),
        "clipping": ("clipping", "clipplaneenable", "clipplane"),
    },
    "pixel": {
        "texture_stages": ("colorop", "colorarg0", "colorarg1", "colorarg2", "alphaop", "alphaarg0", "alphaarg1",
                           "alphaarg2", "resultarg", "texturefactor", "constant", "bumpenvmat00", "bumpenvmat01",
                           "bumpenvmat10", "bumpenvmat11", "bumpenvlscale", "bumpenvloffset"),
        "textures": ("texture", "minfilter", "magfilter", "mipfilter", "addressu", "addressv", "addressw",
                     "bordercolor", "maxanisotropy", "mipmaplodbias", "maxmiplevel", "srgbtexture"),
        "fog": _FOG + ("fogtablemode",),
        "shading": ("shademode", "specularenable"),
    },
}


def fixed_function_group(stage: str, state: str) -> str | None:
    """What a state does for a stage's fixed function (`"lighting"` for LightType in "vertex"), or None."""
    key = state.lower()
    return next((g for g, names in FIXED_FUNCTION[stage].items() if key in names), None)


def state_type(state: str) -> str | None:
    """The enum or flag type a state takes (`SrcBlend` -> `D3DBLEND`), or None."""
    return _STATE_TYPES.get(state.lower())


def _lookup(table: dict, type_name: str, word: str) -> tuple | None:
    """(canonical name, value) of `word` in one enum/flag type, in any case, with or without its prefix."""
    w = word.upper()
    for p in _PREFIXES.get(type_name, ()) + (type_name + "_",):
        if w.startswith(p):
            w = w[len(p):]
            break
    for name, value in table.items():
        if name.upper() == w:
            return name, value
    return None


def enum_value(state: str, word: str) -> tuple | None:
    """(canonical name, D3D value) of an enum/flag name written for `state`, or None if it is none of its names.
    Boolean words (`TRUE`, `false`) are Python bools for every state."""
    t = state_type(state)
    if t is not None:
        table = ENUM_VALUES.get(t) or FLAGS.get(t)
        hit = _lookup(table, t, word)
        if hit is not None:
            return hit
    if word.upper() in ("TRUE", "FALSE"):
        return word.upper() == "TRUE", word.upper() == "TRUE"
    return None


def is_mask_state(state: str) -> bool:
    """A state whose value is a bit mask (ColorWriteEnable): its flag expressions evaluate to the integer."""
    return state_type(state) == "D3DCOLORWRITEENABLE"


def flag_text(state: str, value: int) -> str | None:
    """A flag state's value as its names joined by `|` (`Texture|Complement`), or None if no names cover it."""
    t = state_type(state)
    table = FLAGS.get(t, {})
    if t == "D3DTA":  # a selector (low bits) plus modifier bits
        sel = next((n for n, v in table.items() if v == (value & 0xF)), None)
        mods = [n for n, v in table.items() if v >= 0x10 and value & v]
        rest = value & ~0xF & ~sum(table[m] for m in mods)
        return None if sel is None or rest else "|".join([sel] + mods)
    names = [n for n, v in table.items() if v and value & v]
    if sum(table[n] for n in names) != value:
        return None
    return "|".join(names) if names else "0"
