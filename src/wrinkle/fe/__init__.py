"""Finite-element bilayer model: 16-node plane-strain quadrilaterals with growth."""
