"""Planes, joints and blocks as half-spaces: orientation (Eq. 1-4, 11-13), joints and their
extents (Eq. 14-16), blocks as lists of faces, clipping a joint's shape to a box, the tolerances
relative to the domain, and the vertices, face polygons and volumes of a block computed after
slicing (``vertices``).

Imports only ``core.validation``.
"""
