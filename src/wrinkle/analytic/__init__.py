"""Analytic (Stroh) linear bifurcation analysis, critical states and asymptotics."""
