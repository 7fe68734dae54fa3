"""Generated files fxtool ships, each naming its generator and inputs in its header: regenerated, never edited."""
