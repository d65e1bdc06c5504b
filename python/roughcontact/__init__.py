"""roughcontact: the dynamics of rough contacts on numpy arrays.

Units are SI throughout (metres, pascals, newtons, seconds) unless a symbol is normalised
(delta*, P*, u, tau, Omega), as in the CLI.
"""

from ._core import __version__

__all__ = ["__version__"]
