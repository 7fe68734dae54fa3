"""Backends: generators that read the typed effect model (GLSL, NumPy)."""
