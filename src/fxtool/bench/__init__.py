"""Benchmarks (`fxtool bench`) and adversarial stress tests (`fxtool stress`) of shader entries, NumPy and GL."""
