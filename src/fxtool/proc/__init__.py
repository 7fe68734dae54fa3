"""Analyses and model-to-model passes shared by every consumer: reachability, constant folding, value ranges, spaces."""
