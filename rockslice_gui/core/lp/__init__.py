"""Every linear program of the method: the LPs written out (``programs``: Eq. 7 / 16 rows), the
HiGHS reference that decides whatever is doubtful (``highs``: Eq. 7, 8, 16, 17, 18), the
compiled small-LP batches (``kernel``), culling by bounding spheres and boxes (``culling``,
Eq. 17, Fig. 18) and Goodman & Shi's removability LP of a block's contacts (``removability``).

Imports only ``core.validation`` and ``core.geometry``.
"""
