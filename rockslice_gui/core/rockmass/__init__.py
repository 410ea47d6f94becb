"""Joint sets and what describes a rock mass: a set's fields in a file (``jointfields``,
``jointsets``), drawing its joints (``generation``: placement, Fisher / von Mises scatter, sizes
from ``distributions``), fracture intensity P10 / P21 / P32 (``intensity``), and the stereonet's
math (``stereonet``, ``density``).

Imports only ``core.validation``, ``core.geometry``, ``core.lp`` and ``core.slicing``.
"""
