#!/usr/bin/env bash
# The main job on the samples: install fxtool (into the active virtual environment, else .venv/ in the clone),
# lint every sample, transpile every technique pass of every sample to GLSL 330 (validated by glslangValidator
# when it is installed) and render the Oren-Nayar sample.
set -uo pipefail
cd "$(dirname "$0")/.."
. tools/venv.sh  # PY: the active virtual environment's python, or .venv/ (created when missing)
"$PY" -m pip install -q --disable-pip-version-check '.[image]' || exit 2
out=out
mkdir -p "$out/glsl"

echo "== fxtool lint samples/  (samples/seed/part1_naming.fx breaks the naming convention on purpose)"
fxtool lint samples/ --statistics
echo
echo "== fxtool glsl: every sample, target 330 -> $out/glsl/"
status=0
for f in $(find samples -name '*.fx' ! -name 'part3_verbatim_broken.fx' | sort); do
  name=$(echo "${f#samples/}" | sed 's|/|_|g; s|\.fx$||')  # seed/part2_white.fx -> seed_part2_white
  if fxtool glsl "$f" -I samples --target 330 -o "$out/glsl/$name"; then
    n=$(ls "$out/glsl/$name"/*.vert 2>/dev/null | wc -l)
    if command -v glslangValidator >/dev/null 2>&1; then
      for s in "$out/glsl/$name"/*.vert "$out/glsl/$name"/*.frag; do
        glslangValidator "$s" >/dev/null || { echo "   glslangValidator rejected $s"; status=1; }
      done
    fi
    echo "   $f: $n pass(es)"
  else
    status=1
  fi
done
echo
echo "== fxtool reflect samples/seed/part3_verbatim_broken.fx (the seed's listing as published: expected to fail)"
fxtool reflect samples/seed/part3_verbatim_broken.fx && status=1
echo
echo "== fxtool render samples/oren_nayar.fx -> $out/oren_nayar.png"
fxtool render samples/oren_nayar.fx --mesh sphere --size 256x256 -o "$out/oren_nayar.png" || status=1
echo
echo "fxtool is installed in $VIRTUAL_ENV; to use it from your shell: source $VIRTUAL_ENV/bin/activate"
exit $status
