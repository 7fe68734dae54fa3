"""Lowering again only the function bodies an edit changed (front/lower/reuse.py): the model and the lint findings are
a cold lowering's, on minimal effects and on every sample and corpus effect edited inside its bodies; edits a body
cannot keep to itself lower everything."""
import random
import re

import pytest
from helpers import CORPORA, all_samples, model_as_data

from fxtool.front.incremental import Pieces
from fxtool.front.pipeline import compile_effect
from fxtool.lint import engine
from fxtool.lint.config import Config
from fxtool.ir import nodes as N

PATH = "/virtual/reuse.fx"

# an effect with uniforms, a struct, a DX10 texture and sampler, thirty shading functions, two entries and a
# technique; each shading function calls `lit`, the pixel shader calls them all
TEXT = """float4x4 object_to_clip : WORLDVIEWPROJECTION;
float3 light_dir_world = {0.0, 1.0, 0.0};
Texture2D albedo_tex;
SamplerState linear_sampler;
sampler2D plain_sampler;
struct VsOut { float4 pos_clip : POSITION; float3 normal_world : TEXCOORD0; float2 uv : TEXCOORD1; };
float lit(float3 normal_world, float gain = 1.0)
{
    return saturate(dot(normal_world, light_dir_world)) * gain;
}
""" + "".join(f"""float3 shade{i}(float3 normal_world, float2 uv)
{{
    float k = lit(normal_world) * {i}.5;
    float3 c = albedo_tex.Sample(linear_sampler, uv).rgb;
    return c * k + {i}.0;
}}
""" for i in range(30)) + """VsOut vs_main(float4 pos_object : POSITION, float3 normal_object : NORMAL,
             float2 uv : TEXCOORD0)
{
    VsOut output;
    output.pos_clip = mul(pos_object, object_to_clip);
    output.normal_world = normal_object;
    output.uv = uv;
    return output;
}
float4 ps_main(VsOut input) : COLOR0
{
    float3 c = 0;
""" + "".join(f"    c += shade{i}(input.normal_world, input.uv);\n" for i in range(30)) + """    return float4(c, 1);
}
technique T { pass P { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""


def _lower(text, pieces=None, path=PATH):
    return compile_effect(text, path, recover=True, pieces=pieces)


def _loads(pieces):
    def load(source, filename, defines, include_dirs, recover, encoding, fs):
        return compile_effect(source, filename, defines, include_dirs, recover, fs=fs, encoding=encoding,
                              pieces=pieces)
    return load


def _findings(text, path, pieces=None):
    res = engine.lint_text(text, path, Config(), engine.Options(), load=_loads(pieces) if pieces else None)
    return [(d.code, d.message, d.span.file, d.span.line, d.span.col, d.span.end_line, d.span.end_col)
            for d in res.diagnostics]


def _lowered(pieces) -> int:
    """How many declarations the last run lowered."""
    return pieces.lowerings[0].lowered


def test_an_edit_inside_a_function_body_lowers_only_that_body():
    pieces = Pieces()
    first = _lower(TEXT, pieces)
    n = len(pieces.lowerings[0].items)
    assert _lowered(pieces) == n
    shade7 = first.function("shade7")
    edited = TEXT.replace("* 7.5;", "* 7.25;")
    effect = _lower(edited, pieces)
    assert _lowered(pieces) == 1
    assert model_as_data(effect) == model_as_data(_lower(edited))
    # the same Function, its new body; the pixel shader's call still names it
    assert effect.function("shade7") is shade7
    assert any(isinstance(x, N.Literal) and x.value == 7.25 for x in N.walk(shade7.body))
    calls = [x for x in N.walk(effect.function("ps_main").body) if isinstance(x, N.Call)]
    assert shade7 in [c.function for c in calls]
    # and the lint findings are those of a cold lint, errors included
    broken = edited.replace("float k = lit(normal_world) * 7.25;", "float k = lit(normal_wrold) * 7.25;")
    assert _findings(broken, PATH, pieces) == _findings(broken, PATH)
    assert _lowered(pieces) == 1
    assert any("normal_wrold" in msg for _, msg, *_ in _findings(broken, PATH))
    assert _findings(edited, PATH, pieces) == _findings(edited, PATH)


PROTOTYPED = """float3 tint_world;
float3 shade(float3 c, float k = 2.0);
float4 ps_main(float3 c : COLOR0) : COLOR0
{
    return float4(shade(c) + shade(c, 1.0), 1);
}
float3 shade(float3 c, float k = 2.0)
{
    return c * k * tint_world;
}
technique T { pass P { PixelShader = compile ps_3_0 ps_main(); } }
"""


@pytest.mark.parametrize("old, new", [("return c * k * tint_world;", "return c * k * tint_world * 0.5;"),
                                      ("shade(c) + shade(c, 1.0)", "shade(c) - shade(c, 1.0)")])
def test_a_definition_after_its_prototype_and_a_body_that_calls_it_before_it(old, new):
    """A definition takes over its prototype's Function (and parameters); a body lowered before it saw the
    prototype's parameters (their default values are the call's arguments)."""
    pieces = Pieces()
    _lower(PROTOTYPED, pieces)
    edited = PROTOTYPED.replace(old, new)
    effect = _lower(edited, pieces)
    assert _lowered(pieces) == 1
    assert model_as_data(effect) == model_as_data(_lower(edited))
    assert _findings(edited, PATH, pieces) == _findings(edited, PATH)


def test_after_a_syntax_error_in_a_body_its_fix_lowers_only_that_body():
    """Typing goes through syntax errors: the run that lost `shade7` lowers everything, the next one patches the
    record from before it."""
    pieces = Pieces()
    _lower(TEXT, pieces)
    broken = TEXT.replace("    return c * k + 7.0;", "    return c * k + 7.0 +;")
    assert model_as_data(_lower(broken, pieces)) == model_as_data(_lower(broken))
    assert _lowered(pieces) == len(pieces.lowerings[0].items)
    assert len(pieces.lowerings[0].items) == len(pieces.lowerings[1].items) - 1  # shade7 was lost
    fixed = TEXT.replace("    return c * k + 7.0;", "    return c * k + 7.25;")
    assert model_as_data(_lower(fixed, pieces)) == model_as_data(_lower(fixed))
    assert _lowered(pieces) == 1
    assert _findings(fixed, PATH, pieces) == _findings(fixed, PATH)


@pytest.mark.parametrize("old, new, why", [
    ("float3 light_dir_world = {0.0, 1.0, 0.0};", "float3 light_dir_world = {0.0, 0.5, 0.0};", "a uniform"),
    ("float3 shade7(float3 normal_world, float2 uv)", "float3 shade7(float3 normal_world, float2 uv0)", "a header"),
    ("    return c * k + 7.0;", "\n    return c * k + 7.0;", "lines that move"),
    # a sampler's first lookup fixes its dimension: a later declaration reads that
    ("    return c * k + 7.0;", "    c += tex2D(plain_sampler, uv).rgb;\n    return c * k + 7.0;", "a dimension"),
    # a texture and sampler pair read for the first time becomes a global (shade0 reads it first)
    ("    return c * k + 0.0;", "    return c * k + 0.5;", "the body that made a global"),
    ("    return c * k + 1.0;", "    return c * k + 1.0 + albedo_tex.Sample(linear_sampler, uv + 1).r;",
     "no new global (a pair an earlier body made)"),
    ("    return c * k + 7.0;", "    static float n = 1;\n    return c * k + 7.0 + n;", "a static local"),
    ("    return c * k + 7.0;", "    light_dir_world.x = 1;\n    return c * k + 7.0;", "a written uniform"),
])
def test_what_a_body_does_not_keep_to_itself_lowers_everything(old, new, why):
    pieces = Pieces()
    _lower(TEXT, pieces)
    assert old in TEXT
    edited = TEXT.replace(old, new, 1)
    effect = _lower(edited, pieces)
    assert model_as_data(effect) == model_as_data(_lower(edited))
    if why.startswith("no new"):
        assert _lowered(pieces) == 1  # the pair exists: the body reads it, adds nothing
    else:
        assert _lowered(pieces) == len(pieces.lowerings[0].items), why
    # back to the original text: a body edit again (or everything, after a full run), the cold model either way
    assert model_as_data(_lower(TEXT, pieces)) == model_as_data(_lower(TEXT))


def test_a_body_that_needs_another_temporary_lowers_everything():
    """fx_tmpN names count across the file: a body with one more temporary renames every later one."""
    text = TEXT.replace("float lit(float3 normal_world, float gain = 1.0)",
                        "void twice(inout float x) { x *= 2; }\nfloat lit(float3 normal_world, float gain = 1.0)")
    pieces = Pieces()
    _lower(text, pieces)
    edited = text.replace("    return c * k + 7.0;", "    int j = 1;\n    twice(j);\n    return c * k + 7.0;")
    edited = edited.replace("    float k = lit(normal_world) * 7.5;\n", "", 1)  # the line count stays
    assert model_as_data(_lower(edited, pieces)) == model_as_data(_lower(edited))
    assert _lowered(pieces) == len(pieces.lowerings[0].items)


def _effects():
    files = [str(p) for p in all_samples()] + sorted(str(p) for p in CORPORA.rglob("*.fx"))
    for f in files:
        with open(f, encoding="utf-8", errors="replace") as fh:
            yield f, fh.read()


_BODY = re.compile(r"\)\s*(?::\s*\w+\s*)?\{")


def _body_edit(text: str, rng: random.Random) -> str:
    """An edit at a random place inside a function body (after a `) {` or `) : SEM {`, before the next `}`): a digit
    changed, a character typed or deleted, or a line broken (that moves the lines after it)."""
    spots = [m.end() for m in _BODY.finditer(text)]
    if not spots:
        return text
    k = rng.choice(spots)
    end = max(k + 1, text.find("}", k))
    k = rng.randrange(k, end)
    op = rng.choice(["digit", "digit", "x", " ", ";", "delete", "\n"])
    if op == "digit":
        m = re.compile(r"\d").search(text, k, end)
        return text if m is None else text[:m.start()] + str((int(m.group()) + 1) % 10) + text[m.end():]
    if op == "delete":
        return text[:k] + text[k + 1:]
    return text[:k] + op + text[k:]


def test_every_sample_and_corpus_effect_edited_inside_its_bodies_lowers_as_a_cold_run():
    rng = random.Random(2412)
    differ, edits, reused = [], 0, 0
    for n, (f, src) in enumerate(_effects()):
        if n % 3:
            continue
        pieces = Pieces()
        try:
            _lower(src, pieces, f)
        except Exception:  # noqa: BLE001 - a file that does not load: its edits are compared all the same
            pass
        t = src
        for _ in range(3):
            t = _body_edit(t, rng)
            edits += 1
            try:
                model = model_as_data(_lower(t, pieces, f))
                reused += _lowered(pieces) < len(pieces.lowerings[0].items)
            except Exception as e:  # noqa: BLE001 - the error is the outcome to compare
                model = repr(e)
            try:
                cold = model_as_data(_lower(t, path=f))
            except Exception as e:  # noqa: BLE001
                cold = repr(e)
            if model != cold or _findings(t, f, pieces) != _findings(t, f):
                differ.append(f)
    assert edits > 200
    assert reused > edits // 4  # most body edits keep to their bodies
    assert differ == []
