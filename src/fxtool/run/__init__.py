"""Running shaders: the NumPy rasteriser (render), the Mesa driver (mesa), the GL timing harness (gl) and
random complete input batches for an entry (batch)."""
