"""wrinkle: reproduction of 'Wrinkling of differentially growing bilayers with similar film
and substrate moduli' (Shen, Fu, Pirrera, Groh).

Layers, bottom up: :mod:`wrinkle.material` (the material law), :mod:`wrinkle.prestate`,
:mod:`wrinkle.io` (netCDF with provenance, atomic writes), :mod:`wrinkle.continuation` (the
generic engine); :mod:`wrinkle.analytic` (Stroh condition, critical states, asymptotics, c1)
and :mod:`wrinkle.fe` (the FE model); :mod:`wrinkle.path` (explorations on the engine); the
analytic and FE stages' parameter studies beside them (``analytic.studies``, ``fe.studies``);
:mod:`wrinkle.plots`, :mod:`wrinkle.verify`, :mod:`wrinkle.cli`.
"""

__version__ = "0.1.0"
