"""rockslice_gui: the rock slicing method of Boon, Houlsby & Utili, for the classroom and the command line."""

__version__ = "0.1.0"
