"""Sequential subdivision (sections 2.2-2.6, 3.4) and what it records.

``slicer`` runs the joints one at a time over the block store (``store``); ``subdivision`` does
one joint step and ``batch`` decides its cuts (Eq. 7 / 16) and the children's measures (Eq. 17,
18: minimum size, aspect); ``settings`` and ``progress`` say what a run is asked to do and how it
is watched; ``sequence`` and ``genesis`` order the joints (section 2.5); ``concave`` clusters the
blocks of construction joints into concave blocks and ``excavation`` removes the blocks of a zone
(section 3.4); ``steplog``, ``result`` and ``replay`` are the record of a run and its replay for
the step player; ``reslicing`` re-runs from step k; ``parallel`` and ``dask_scheduler`` slice
independent lineages in other processes; ``block_shapes`` builds any block's display geometry.

Imports only ``core.validation``, ``core.geometry`` and ``core.lp``.
"""
