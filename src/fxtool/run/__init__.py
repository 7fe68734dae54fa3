"""Running shaders: the NumPy rasteriser (render), the Mesa driver (mesa) and the GL timing harness (gl)."""
