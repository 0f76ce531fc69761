"""Finite-element bilayer model: plane-strain Lagrange quadrilaterals of degree p (default the
16-node bicubic) with growth."""
