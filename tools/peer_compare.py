"""Peer comparison: fxtool's GLSL backend against glslangValidator -D (HLSL front end) + spirv-cross, per sample pass.

For each technique pass of each sample, both pipelines produce GLSL 330; the script reports whether each
produced a program, whether it links in Mesa (moderngl EGL) and whether the vertex shader writes gl_Position.
glslang's HLSL front end does not accept D3D9 effect syntax, so the peer gets the preprocessed source with
technique blocks, texture declarations and sampler_state initializers removed (what a user would have to do),
and `--hlsl-dx9-compatible`. Compile-time arguments (`compile ps_2_0 f(1)`) cannot be passed to the peer.

    python tools/peer_compare.py [samples/*.fx ...] [--json]
"""
from __future__ import annotations

import argparse
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "src"))


def strip_effect(text: str) -> str:
    """Remove what glslang's HLSL parser rejects in a D3D9 effect: techniques, textures, sampler_state blocks."""
    out = []
    i = 0
    pat = re.compile(r"\btechnique\w*\s+\w*\s*(<[^>]*>)?\s*\{")
    while True:
        m = pat.search(text, i)
        if not m:
            out.append(text[i:])
            break
        out.append(text[i:m.start()])
        depth, j = 1, m.end()
        while j < len(text) and depth:
            depth += {"{": 1, "}": -1}.get(text[j], 0)
            j += 1
        i = j
    text = "".join(out)
    text = re.sub(r"\b(texture|texture1D|texture2D|texture3D|textureCUBE)\s+\w+\s*(<[^>]*>)?\s*;", "", text)
    text = re.sub(r"=\s*sampler_state\s*\{[^}]*\}", "", text)
    return text


def preprocessed(path: str) -> str:
    from fxtool.front.preprocess import preprocess
    with open(path, encoding="utf-8") as f:
        src = f.read()
    return preprocess(src, path, {}, []).text


def peer_transpile(hlsl: str, vs_entry: str, ps_entry: str, workdir: str) -> tuple:
    """(vertex, fragment) GLSL 330 from glslang -D + spirv-cross, or (None, error text)."""
    src = os.path.join(workdir, "effect.hlsl")
    with open(src, "w", encoding="utf-8") as f:
        f.write(hlsl)
    result = []
    for entry, stage in ((vs_entry, "vert"), (ps_entry, "frag")):
        spv = os.path.join(workdir, f"{stage}.spv")
        r = subprocess.run(["glslangValidator", "-D", "-V", "--hlsl-dx9-compatible", "-e", entry, "-S", stage,
                            src, "-o", spv], capture_output=True, text=True)
        if r.returncode != 0:
            return None, f"glslang {stage}: " + " ".join((r.stdout + r.stderr).split("\n")[1:3]).strip()
        r = subprocess.run(["spirv-cross", "--version", "330", "--no-es", spv], capture_output=True, text=True)
        if r.returncode != 0:
            return None, f"spirv-cross {stage}: {r.stderr.strip()[:200]}"
        result.append(r.stdout)
    return tuple(result)


_CTX = None


def links(vertex: str, fragment: str) -> tuple:
    """(True, '') when the program links in the EGL driver; (None, why) when no driver is available."""
    global _CTX
    try:
        import moderngl
        if _CTX is None:
            _CTX = moderngl.create_standalone_context(backend="egl", require=330)
    except Exception as e:  # no EGL here: cannot decide
        return None, f"no EGL context: {e}"
    try:
        _CTX.program(vertex_shader=vertex, fragment_shader=fragment).release()
        return True, ""
    except Exception as e:
        return False, " ".join(str(e).split())[:160]


def writes_position(vertex: str) -> bool:
    return re.search(r"\bgl_Position\s*=", vertex) is not None


def compare(paths) -> list:
    import fxtool
    from fxtool.back.glsl import emit_pass
    from fxtool.diagnostics import FxError
    rows = []
    work = tempfile.mkdtemp(prefix="fxtool-peer-")
    try:
        for path in paths:
            try:
                effect = fxtool.load(path)
            except FxError as e:
                rows.append({"sample": os.path.relpath(path, REPO), "pass": "-", "error": str(e)})
                continue
            stripped = strip_effect(preprocessed(path))
            for tech in effect.techniques:
                for p in tech.passes:
                    row = {"sample": os.path.relpath(path, REPO), "pass": f"{tech.name}.{p.name}"}
                    try:
                        prog = emit_pass(effect, tech.name, p.name, "330")
                        ok, why = links(prog.vertex, prog.fragment)
                        row["fxtool"] = {"program": True, "links": ok, "gl_Position": writes_position(prog.vertex),
                                         "why": why}
                    except FxError as e:
                        row["fxtool"] = {"program": False, "links": False, "gl_Position": False, "why": str(e)}
                    vs, ps = p.vertex_shader, p.pixel_shader
                    if vs is None or ps is None:
                        row["peer"] = {"program": False, "links": False, "gl_Position": False,
                                       "why": "a NULL shader stage"}
                    else:
                        note = " (compile arguments dropped)" if vs.args or ps.args else ""
                        peer = peer_transpile(stripped, vs.function.name, ps.function.name, work)
                        if peer[0] is None:
                            row["peer"] = {"program": False, "links": False, "gl_Position": False,
                                           "why": peer[1] + note}
                        else:
                            ok, why = links(*peer)
                            row["peer"] = {"program": True, "links": ok, "gl_Position": writes_position(peer[0]),
                                           "why": why + note}
                    rows.append(row)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return rows


def _mark(v) -> str:
    return {True: "yes", False: "no", None: "?"}[v]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("paths", nargs="*", help="effect files (default: every sample)")
    ap.add_argument("--json", action="store_true", help="print the rows as JSON")
    args = ap.parse_args(argv)
    for tool in ("glslangValidator", "spirv-cross"):
        if shutil.which(tool) is None:
            print(f"{tool} not found (apt-get install -y glslang-tools spirv-cross)", file=sys.stderr)
            return 2
    paths = args.paths or sorted(p for p in glob.glob(os.path.join(REPO, "samples", "**", "*.fx"), recursive=True)
                                 if not p.endswith("part3_verbatim_broken.fx"))
    rows = compare(paths)
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    print(f"{'sample':38} {'pass':34} {'fxtool link/pos':16} {'glslang+spirv-cross link/pos':29} peer note")
    totals = {"fxtool": 0, "peer": 0}
    n = 0
    for r in rows:
        if "error" in r:
            print(f"{r['sample']:38} load error: {r['error']}")
            continue
        n += 1
        f, q = r["fxtool"], r["peer"]
        for k, v in (("fxtool", f), ("peer", q)):
            totals[k] += bool(v["links"] and v["gl_Position"])
        print(f"{r['sample']:38} {r['pass']:34} {_mark(f['links']) + '/' + _mark(f['gl_Position']):16} "
              f"{_mark(q['links']) + '/' + _mark(q['gl_Position']):29} {q['why'][:90]}")
    print(f"\npasses that link and write gl_Position: fxtool {totals['fxtool']}/{n}, "
          f"glslang+spirv-cross {totals['peer']}/{n}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
