"""wrinkle: reproduction of 'Wrinkling of differentially growing bilayers with similar film
and substrate moduli' (Shen, Fu, Pirrera, Groh).

Layers: :mod:`wrinkle.material` (the material law), :mod:`wrinkle.prestate`,
:mod:`wrinkle.analytic` (Stroh condition, critical states, asymptotics), :mod:`wrinkle.sweeps`
(parameter studies -> xarray), :mod:`wrinkle.io` (netCDF with provenance, atomic writes),
:mod:`wrinkle.plots`, :mod:`wrinkle.verify`, :mod:`wrinkle.cli`.
"""

__version__ = "0.1.0"
