"""`fxtool lsp`: a language server for effect files (pygls), over the lint engine and the typed model."""
