"""rockslice_gui: the rock slicing method of Boon, Houlsby & Utili, for the classroom and the command line."""

from .userdirs import use_user_kernel_cache

__version__ = "0.1.0"

# Before any kernel is compiled or loaded: numba caches them in the user's folder, not the package's.
use_user_kernel_cache()
