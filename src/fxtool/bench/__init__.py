"""Benchmarks (`fxtool bench`) and adversarial stress tests (`fxtool stress`) of shader entries run on the NumPy and GL backends."""
