"""TOML parsing: the standard library's tomllib (Python 3.11+), else its backport tomli (a dependency on 3.10)."""
try:
    import tomllib as _toml
except ModuleNotFoundError:  # Python 3.10
    import tomli as _toml

loads = _toml.loads
TOMLDecodeError = _toml.TOMLDecodeError
