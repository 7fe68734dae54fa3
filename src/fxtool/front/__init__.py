"""Front end: preprocess, parse (Lark), lower to the typed effect model."""
