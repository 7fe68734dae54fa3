"""The registry of fxtool's diagnostic codes: each code once, with its constant, severity and one-line meaning.

Every module that reports a code imports its constant from here (a test forbids writing a code anywhere else);
docs/diagnostics.md documents each at length, and a test checks that it lists exactly these codes. Lint rules
have codes of their own (C001, N001, H001: `lint/registry.py`, docs/rules/).
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Code:
    code: str  # "E0200"
    name: str  # the constant: "E_UNDECLARED"
    severity: str  # "error" | "warning"
    meaning: str  # one line


_MEANINGS: dict[str, str] = {}


def _code(code: str, meaning: str) -> str:
    assert code not in _MEANINGS, code
    _MEANINGS[code] = meaning
    return code


def describe(code: str) -> Code | None:
    """The registry's entry for a code, None for one it does not have (a lint rule's, or a typo)."""
    return REGISTRY.get(code)


# ---------------------------------------------------------------- input files (front end)
E_SYNTAX = _code("E0001", "syntax error: an unexpected token")
E_LEXICAL = _code("E0002", "unexpected character, unterminated string, or a bad octal literal")
E_NESTING = _code("E0003", "input nested too deeply")
E_UTF8 = _code("E0004", "invalid UTF-8")
E_NUL = _code("E0005", "NUL byte in the source (a binary file)")
E_UNREADABLE = _code("E0006", "the file cannot be read")
E_ASSEMBLY = _code("E0007", "a D3D shader-assembly file: fxtool reads HLSL only")
E_PREPROCESSOR = _code("E0100", "preprocessor error (bad directive, bad macro use, unterminated #if)")
E_ERROR_DIRECTIVE = _code("E0101", "#error")
E_INCLUDE_NOT_FOUND = _code("E0102", "include file not found")
E_INCLUDE_CYCLE = _code("E0103", "include cycle, or includes nested too deeply")
E_COMMENT = _code("E0104", "unterminated /* comment")

# ---------------------------------------------------------------- names, types, statements (lowering)
E_UNDECLARED = _code("E0200", "undeclared identifier or unknown type")
E_NO_FUNCTION = _code("E0201", "undeclared function")
E_NO_OVERLOAD = _code("E0202", "no matching overload, or an ambiguous call")
E_SWIZZLE = _code("E0203", "invalid swizzle, matrix swizzle or struct field")
E_TYPE = _code("E0204", "type mismatch")
E_REDEFINED = _code("E0205", "redefinition")
E_NO_RETURN = _code("E0206", "a non-void function can reach its end without returning a value")
E_LVALUE = _code("E0207", "assignment to something that is not an l-value")
E_ARGS = _code("E0208", "wrong number of arguments or components")
E_TECH_FUNCTION = _code("E0210", "a pass names a shader entry point that is not a defined function")
E_PROFILE = _code("E0211", "unknown shader profile, or a profile of the wrong stage")
E_CONST = _code("E0212", "a constant is required")
E_BAD_STMT = _code("E0213", "break/continue outside a loop, a statement before a switch's first case")
E_STATE = _code("E0214", "a state value that is not a value of that state; D3D10 pass syntax")
E_REGISTER = _code("E0215", "a register binding SM 2/3 cannot use (unknown class or stage, packoffset)")
E_RECURSION = _code("E0220", "recursion (HLSL inlines every call)")
E_VS_DISCARD = _code("E0221", "discard or clip reachable from a vertex shader")
E_DIV_ZERO = _code("E0222", "integer division or modulo by a constant zero")
E_LEGACY_BITWISE = _code("E0224", "a bitwise operator reachable from an SM 1-3 entry")
E_ATTRIBUTE = _code("E0225", "a statement attribute repeated, or two that contradict each other")
E_SWITCH_EXIT = _code("E0240", "`continue` in a switch; (SM 1-3) `return` or `continue` in a switch inside a loop")
E_ENTRY_INTERFACE = _code("E0241", "an SM 1-3 entry interface fxc refuses: a semantic twice, a wide FOG/PSIZE, an "
                          "object output")
E_FOLDED_DIV_ZERO = _code("E0242", "(SM 1-3) a constant `/` or `%` by a local or static that holds zero")
E_UNROLL = _code("E0243", "a bare [unroll] on a loop of 1024 iterations or more")
E_NEGATIVE_UINT = _code("E0244", "(SM 1-3) a negative int constant converted to uint")

# ---------------------------------------------------------------- command line (every command)
E_MISSING_PACKAGE = _code("E0010", "a feature needs an optional package that cannot be imported")
E_OUTPUT = _code("E0011", "an output or report file cannot be written")
E_SET = _code("E0012", "a --set NAME=VALUE that cannot be used")
E_MISSING_PROGRAM = _code("E0013", "a feature needs an external program that is not on PATH")

# ---------------------------------------------------------------- warnings (the effect still loads)
W_TRUNCATION = _code("W0001", "implicit truncation of a vector or matrix")
W_LEGACY_FOR_SCOPE = _code("W0002", "a for-init variable used after its loop (legacy scope)")
W_INCLUDE_CASE = _code("W0003", "an #include that matches a file only when case is ignored")
W_UNIFORM_WRITTEN = _code("W0004", "a function writes a uniform (each invocation its own copy)")
W_D3D10_TECHNIQUE = _code("W0005", "a technique10/technique11 block or a D3D10 state object, skipped")
W_ENCODING = _code("W0006", "a source file that is not UTF-8, read as Windows-1252")
W_INCLUDE_DIR = _code("W0007", "an -I include folder that does not exist")

# ---------------------------------------------------------------- lint
E_SELECTOR = _code("E0300", "unknown rule selector")
E_CONFIG = _code("E0301", "invalid or missing lint configuration")
E_STDIN_MIXED = _code("E0302", "'-' (standard input) combined with other paths")
E_JOBS = _code("E0303", "-j below 1")
E_STDIN_OPTION = _code("E0320", "--watch or --add-noqa given standard input")
E_INTERNAL = _code("E0999", "internal error in a lint rule or a scene job; GLSL written that does not validate")

# ---------------------------------------------------------------- GLSL backend
G_TARGET = _code("G0100", "unknown GLSL target")
G_SELECT = _code("G0101", "unknown technique, pass or entry; a shader array index that selects nothing")
G_UNSUPPORTED = _code("G0102", "the target cannot express a construct")
G_SEMANTIC = _code("G0103", "missing or unusable semantic on a shader input or output")
G_STAGE = _code("G0104", "a construct not allowed in this stage")
G_WRITE = _code("G0105", "an output file cannot be written")
G_ASM = _code("G0106", "shader assembly in a pass")
G_FIXED = _code("G0107", "a pass with no programmable stage (fixed function only)")
G_NO_CONTEXT = _code("G0200", "no headless GL context (moderngl or Mesa's EGL missing)")

# ---------------------------------------------------------------- NumPy backend and renderer
E_LOOP_LIMIT = _code("E0500", "a loop ran more than 65536 iterations")
E_UNSUPPORTED = _code("E0501", "a construct the NumPy backend does not support")
E_ENTRY = _code("E0502", "no entry point, technique or pass by that name; an entry port without a semantic")
E_ARGS_VALUE = _code("E0503", "invalid --args value")
E_RENDER = _code("E0510", "the pass cannot be drawn")
E_OPTION = _code("E0511", "invalid render option")

# ---------------------------------------------------------------- bench and stress
E_BENCH_SPEC = _code("E0800", "invalid bench spec")
E_DOMAIN = _code("E0801", "invalid input domain")
E_BENCH_ENTRY = _code("E0802", "no entry point by that name")
E_BENCH_UNIFORM = _code("E0803", "invalid or unknown uniform")
E_BENCH_OUTPUT = _code("E0804", "an entry without the output the spec names")
E_BENCH_INPUT = _code("E0805", "an entry input without a domain")
E_STRESS_OPTION = _code("E0806", "invalid stress option")
E_GL_RUN = _code("E0807", "the gl backend cannot run the entry")

# ---------------------------------------------------------------- scene builds
M_SYNTAX = _code("E0900", "the manifest is not valid TOML, not UTF-8, or cannot be read")
M_KEY = _code("E0901", "an unknown or missing manifest table or key, or a value of the wrong type")
M_TARGET = _code("E0902", "an unknown target in the manifest")
M_PATH = _code("E0903", "an effect path that matches no file or lies outside the manifest's folder")
M_DEFINE = _code("E0904", "a define name or value that cannot be used")
M_EXCLUDE = _code("E0905", "an exclude that names a define or value the entry does not have")
E_FIXED = _code("E0906", "a fixed uniform value that does not fit its uniform")
E_WRITE = _code("E0908", "a scene output, report, depfile or cache folder cannot be written")
E_VERIFY = _code("E0909", "--verify: a specialised pass gives other results than its unspecialised form")
M_SELECT = _code("E0910", "a manifest technique or pass glob that matches nothing")
E_JOB_FAILED = _code("E0911", "a scene job lost its worker or ran past --job-timeout twice")

# ---------------------------------------------------------------- language server
W_LSP_TOO_LARGE = _code("W1000", "a document larger than the language server analyses (it answers, unanalysed)")

# code -> its entry, the constant's name read off this module (so that it is written once)
REGISTRY: dict[str, Code] = {
    value: Code(value, name, "warning" if value.startswith("W") else "error", _MEANINGS[value])
    for name, value in list(globals().items()) if name.isupper() and isinstance(value, str) and value in _MEANINGS}
assert len(REGISTRY) == len(_MEANINGS), "a code bound to two constants"
