"""Typed effect model (IR): types, nodes and the intrinsic table that every backend reads."""
