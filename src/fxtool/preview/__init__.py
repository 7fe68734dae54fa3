"""`fxtool preview`: one self-contained HTML page that draws an effect with WebGL 2 (300es) or WebGL 1 (100es)."""
from .page import build_page, page_data

__all__ = ["build_page", "page_data"]
