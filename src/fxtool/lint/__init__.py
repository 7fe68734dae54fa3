"""The fxtool linter: a registry of rules over the typed effect model, configuration, suppression, fixes, output."""
