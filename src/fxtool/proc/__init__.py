"""Analyses and model-to-model passes shared by every consumer: reachability per pass, constant folding, value ranges, spaces."""
