"""Neovim headless with docs/editors.md's configuration for its version: fxtool's diagnostics arrive."""
import json
import os
import re
import shutil
import subprocess
import sys

import pytest

from helpers import REPO, SAMPLES

NVIM = shutil.which("nvim")
pytestmark = pytest.mark.skipif(NVIM is None and os.environ.get("CI") != "true",
                                reason="neovim is not installed (tools/test.sh installs Debian's)")

WAIT = """
vim.cmd("edit " .. vim.fn.fnameescape(os.getenv("FX_FILE")))
local ok = vim.wait(90000, function() return #vim.diagnostic.get(0) > 0 end, 100)
local out = {}
for _, d in ipairs(vim.diagnostic.get(0)) do
  table.insert(out, { lnum = d.lnum, col = d.col, code = d.code or (d.user_data and d.user_data.lsp
    and d.user_data.lsp.code), message = d.message, source = d.source })
end
local f = io.open(os.getenv("FX_OUT"), "w")
f:write(vim.fn.json_encode({ ok = ok, diagnostics = out }))
f:close()
vim.cmd("qa!")
"""


def nvim_version() -> tuple:
    out = subprocess.run([NVIM, "--version"], capture_output=True, text=True, timeout=30).stdout
    return tuple(int(x) for x in re.search(r"NVIM v(\d+)\.(\d+)", out).groups())


def editors_block(version: tuple) -> str:
    """The Lua set-up docs/editors.md gives for this Neovim: `vim.lsp.config` from 0.11, else start_client."""
    text = (REPO / "docs" / "editors.md").read_text()
    marker = "<!-- nvim-0.11 -->" if version >= (0, 11) else "<!-- nvim-0.7 -->"
    return re.search(re.escape(marker) + r"\s*```lua\n(.*?)```", text, re.S).group(1)


def test_neovim_receives_fxtools_diagnostics(tmp_path):
    assert NVIM, "nvim missing in CI (tools/test.sh installs it)"
    effect = tmp_path / "normal_map.fx"
    shutil.copy(SAMPLES / "part1_naming.fx", effect)
    init = tmp_path / "init.lua"
    init.write_text(editors_block(nvim_version()) + WAIT)
    out = tmp_path / "out.json"
    env = {**os.environ, "FX_FILE": str(effect), "FX_OUT": str(out), "XDG_CONFIG_HOME": str(tmp_path / "cfg"),
           "XDG_DATA_HOME": str(tmp_path / "data"), "XDG_STATE_HOME": str(tmp_path / "state"),
           "PATH": os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", "")}
    subprocess.run([NVIM, "--headless", "--clean", "-u", str(init)], env=env, timeout=150, cwd=tmp_path,
                   stdin=subprocess.DEVNULL, capture_output=True)
    got = json.loads(out.read_text())
    assert got["ok"], "no diagnostics arrived in 90 s"
    from lsp_session import lint_json
    want = sorted((d["location"]["row"] - 1, d["code"]) for d in lint_json(effect))
    assert want  # the sample has findings
    assert sorted((d["lnum"], d["code"]) for d in got["diagnostics"]) == want
    assert {d["source"] for d in got["diagnostics"]} == {"fxtool"}
