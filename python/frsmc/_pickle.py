"""Pickling of frsmc's frozen value objects, so that process pools and Dask can ship them.

Default pickling restores an object's ``__dict__`` behind its constructor's back: a
:class:`~frsmc.FuzzyTuner` would lose its validated native tuner (which cannot be pickled:
it is rebuilt from the configuration instead), and the read-only arrays of a plant, a design
or a result would come back writeable. :func:`reduce_frozen` rebuilds the object through its
constructor from its fields (so it is validated again, as when the user made it) and makes
every array it holds read-only again.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

__all__ = ["reduce_frozen", "freeze_arrays"]


def reduce_frozen(obj: Any) -> tuple[Any, ...]:
    """``__reduce__`` of a frozen dataclass: rebuilt by ``type(obj)(**fields)``.

    Parameters
    ----------
    obj : dataclass instance
        Frozen, with every field passed to ``__init__``.

    Returns
    -------
    tuple
        ``(_rebuild, (cls, fields))`` as :meth:`object.__reduce__` returns.
    """
    fields = {f.name: getattr(obj, f.name) for f in dataclasses.fields(obj) if f.init}
    return (_rebuild, (type(obj), fields))


def _freeze(value: Any) -> None:
    if isinstance(value, np.ndarray):
        value.setflags(write=False)
    elif isinstance(value, dict):
        for v in value.values():
            _freeze(v)
    elif isinstance(value, (tuple, list)):
        for v in value:
            _freeze(v)


def freeze_arrays(obj: Any) -> None:
    """Make every array ``obj`` holds (in its fields, and in their tuples, lists and dicts)
    read-only: the contract of frsmc's value objects.

    Parameters
    ----------
    obj : object
        An object with a ``__dict__``.
    """
    for v in vars(obj).values():
        _freeze(v)


def _rebuild(cls: type, fields: dict[str, Any]) -> Any:
    obj = cls(**fields)
    # Every array of these objects is read-only by contract (a design shared by thousands of
    # scenarios, a result's series); unpickled arrays are fresh copies, so freezing them
    # touches nothing the caller holds.
    freeze_arrays(obj)
    return obj
