#!/usr/bin/env bash
# Installs what the test suite needs (Debian packages for glslangValidator, SPIRV-Cross, make, ninja and Mesa's
# EGL llvmpipe driver; the Python test extras, into the active virtual environment or else .venv/) and runs the
# whole suite. Used by the README and by .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."

need_apt=()
command -v glslangValidator >/dev/null 2>&1 || need_apt+=(glslang-tools)
command -v spirv-cross >/dev/null 2>&1 || need_apt+=(spirv-cross)
# make and ninja: the scene-build tests drive real rebuilds from fxtool's depfile
command -v make >/dev/null 2>&1 || need_apt+=(make)
command -v ninja >/dev/null 2>&1 || need_apt+=(ninja-build)
# neovim: the language server's editor test starts it headless (Debian's: 0.7.2 on bookworm)
command -v nvim >/dev/null 2>&1 || need_apt+=(neovim)
compgen -G "/usr/lib/*/libEGL_mesa.so.0" >/dev/null || need_apt+=(libegl-mesa0 libegl1)
compgen -G "/usr/lib/*/dri/swrast_dri.so" >/dev/null || compgen -G "/usr/lib/*/dri/libdril_dri.so" >/dev/null \
  || need_apt+=(libgl1-mesa-dri)
# chromium and its driver: the preview tests draw pages in headless Chromium with SwiftShader's WebGL
command -v chromium >/dev/null 2>&1 || need_apt+=(chromium)
command -v chromedriver >/dev/null 2>&1 || need_apt+=(chromium-driver)
if [ ${#need_apt[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need_apt[@]}" >/dev/null
  else
    echo "tools/test.sh: missing Debian packages ${need_apt[*]} (run as root to install them)" >&2
  fi
fi

. tools/venv.sh  # PY: the active virtual environment's python, or .venv/ (created when missing)
"$PY" -m pip install -q --disable-pip-version-check -e '.[test]'

# In CI the real-driver checks must run, not skip: fail here if a tool they need is missing.
if [ "${CI:-}" = "true" ]; then
  command -v glslangValidator >/dev/null || { echo "tools/test.sh: glslangValidator missing in CI" >&2; exit 1; }
  "$PY" -c 'import moderngl; moderngl.create_standalone_context(backend="egl", require=330).release()' \
    || { echo "tools/test.sh: no headless GL 3.3 context (Mesa EGL) in CI" >&2; exit 1; }
  command -v nvim >/dev/null || { echo "tools/test.sh: nvim missing in CI (the editor test)" >&2; exit 1; }
fi
exec "$PY" -m pytest -q "$@"
