"""lb1sf68's routines as straight code: the namespace :mod:`.compiled` generates them into.

Importing it generates them from the installed image (:func:`.compiled.fill`); numba's
cache reloads the compiled code's environment by this module's name.  Without the cross
toolchain it stays empty.
"""
from . import compiled as _compiled

_compiled.fill(globals())
