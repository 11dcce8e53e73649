"""Slab-wise slicing on an existing engine: one task per slab, then the merge.

    >>> import mlsslice.distributed as md
    >>> result = md.slice("scan.ply", slabs=8, out="scan.gcode", engine="dask",
    ...                   process="fdm", units_mm=1000, axis=(0, 1, 0))

Each task runs ``mlsslice slice PATH --slab K/N`` through the library (``slice_slab``): it
streams its slab's points (and a halo of the kernel's support) out of the file, slices
them and writes ``part-K.slab`` to ``workdir``; the merge joins the parts and runs the
process stage over the joined layers. The output is the same bytes as the one-machine
``mlsslice slice PATH --slabs N`` (``engine="local"``) with the same settings, whatever
the engine, the workers or the order the tasks finish in.

The input path and ``workdir`` must be visible to every worker under the same names (one
machine, or a shared file system). Dask (``pip install "dask[distributed]"``) and Ray
(``pip install ray``) are optional: only the engine asked for is imported.
"""

from __future__ import annotations

import os
import tempfile
from typing import Any, Optional, Sequence

from . import _mlsslice

__all__ = ["slice", "slice_slab", "merge", "ENGINES"]

#: The engines ``slice`` runs the slabs' tasks on.
ENGINES = ("local", "dask", "ray")


def slice_slab(path: str, slab: int, slabs: int, out: str, settings: dict) -> str:
    """One task: slab ``slab`` (from 1) of ``slabs`` of ``path``, written to ``out``.

    Returns ``out``. Runs in a worker; ``settings`` are ``mlsslice.slice``'s keywords.
    """
    _mlsslice.slice_slab(str(path), slab, slabs, str(out), **settings)
    return str(out)


def merge(parts: Sequence[str], **settings: Any) -> "_mlsslice.Slices":
    """Joins the ``.slab`` files ``parts`` (every slab once, any order) sliced with
    ``settings`` into the result of the one-machine run: ``Slices``, whose ``write`` gives
    the binary's bytes. Raises ``mlsslice.Error`` for a slab missing, repeated or made
    with other settings.
    """
    return _mlsslice.merge_slabs([str(p) for p in parts], **settings)


def _parts(workdir: str, slabs: int) -> list:
    return [os.path.join(workdir, f"part-{k}.slab") for k in range(1, slabs + 1)]


def slice(
    path: str,
    slabs: int,
    out: Optional[str] = None,
    engine: str = "local",
    *,
    workdir: Optional[str] = None,
    client: Any = None,
    **settings: Any,
) -> "_mlsslice.Slices":
    """Slices ``path`` in ``slabs`` slabs, one task per slab on ``engine``, and merges them.

    ``engine``: ``"local"`` (the slabs one after the other in this process, as
    ``mlsslice slice --slabs N``), ``"dask"`` (``client``, else the current
    ``dask.distributed`` client, else a ``LocalCluster`` of this machine's cores) or
    ``"ray"`` (the running Ray, else ``ray.init()``). ``out``: the output file written
    from the merge (format from the extension), or None. ``workdir``: where the parts
    are written (default: a temporary folder removed afterwards; give a shared folder for
    workers on other machines). ``settings``: ``mlsslice.slice``'s keywords (``cusp=``,
    ``process="fdm"``, ``units_mm=``, …). Returns the merged ``Slices``.
    """
    if engine not in ENGINES:
        raise ValueError(f"engine={engine!r}: expected one of {', '.join(ENGINES)}")
    if not isinstance(slabs, int) or slabs < 1:
        raise ValueError(f"slabs={slabs!r}: expected a number of slabs ≥ 1")
    path = os.fspath(path)
    if not path.startswith("synth:"):
        path = os.path.abspath(path)
    if engine == "local":
        result = _mlsslice.slice_slabs(path, slabs, **settings)
        if out is not None:
            result.write(out)
        return result
    temporary = None
    if workdir is None:
        temporary = tempfile.TemporaryDirectory(prefix="mlsslice-slabs-")
        workdir = temporary.name
    try:
        parts = _parts(os.path.abspath(workdir), slabs)
        tasks = [(path, k, slabs, part, dict(settings)) for k, part in zip(range(1, slabs + 1), parts)]
        if engine == "dask":
            done = _run_dask(tasks, client)
        else:
            done = _run_ray(tasks)
        result = merge(done, **settings)
        if out is not None:
            result.write(out)
        return result
    finally:
        if temporary is not None:
            temporary.cleanup()


def _run_dask(tasks: list, client: Any) -> list:
    try:
        from dask.distributed import Client, LocalCluster, get_client
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError('engine="dask" needs dask: pip install "dask[distributed]"') from e
    own = None
    if client is None:
        try:
            client = get_client()
        except ValueError:
            own = Client(LocalCluster(processes=True))
            client = own
    try:
        futures = [client.submit(slice_slab, *task, pure=False) for task in tasks]
        return client.gather(futures)
    finally:
        if own is not None:
            cluster = own.cluster
            own.close()
            cluster.close()


def _run_ray(tasks: list) -> list:
    try:
        import ray
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError('engine="ray" needs ray: pip install ray') from e
    if not ray.is_initialized():
        ray.init()
    remote = ray.remote(slice_slab)
    return ray.get([remote.remote(*task) for task in tasks])
