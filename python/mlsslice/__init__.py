"""mlsslice: adaptive direct slicing of raw point clouds through moving-least-squares surfaces.

    >>> import mlsslice, numpy
    >>> cloud = mlsslice.read("synth:sphere:4000")
    >>> layers = mlsslice.slice(cloud.points, cloud.normals, cusp=0.02)
    >>> layers.write("ball.cli")

``read(path) -> Cloud`` reads every format the ``mlsslice`` binary reads;
``slice(points, normals=None, **options) -> Slices`` slices as ``mlsslice slice`` does, every
flag a keyword with ``_`` for ``-``; ``Slices.write`` writes the binary's bytes. A bad setting
raises ``Error`` (a ``ValueError``) whose ``field`` names the keyword.
"""

from ._mlsslice import OPTIONS, Cloud, Contour, Error, Layer, SliceWarning, Slices, read, slice

# `field` is set on every Error mlsslice raises; this answers for one made by hand.
Error.field = None

__all__ = [
    "OPTIONS", "Cloud", "Contour", "Error", "Layer", "SliceWarning", "Slices", "read", "slice",
]
__version__ = "0.1.0"
