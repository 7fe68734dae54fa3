"""The grammar of DX9 effect files (fx.lark), shipped as package data."""
