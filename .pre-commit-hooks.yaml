# pre-commit hooks for fxtool (https://pre-commit.com): lint DirectX 9 effect files, or lint and apply safe fixes.
- id: fxtool-lint
  name: fxtool lint
  description: "Lint DirectX 9 HLSL effect files: naming convention, space data flow, correctness, numerical hazards."
  entry: fxtool lint --output-format concise
  language: python
  files: \.(fx|fxh|hlsl)$
  require_serial: false
- id: fxtool-lint-fix
  name: fxtool lint --fix
  description: "Lint DirectX 9 HLSL effect files and apply the safe fixes (renames to the convention's names)."
  entry: fxtool lint --fix --output-format concise
  language: python
  files: \.(fx|fxh|hlsl)$
  require_serial: true
