"""Bounded, thread-safe memo of values that many runs compute alike.

Every controller of a scenario follows the same reference, and every run of a sweep over
anything but the sensor and the sample time gets the same noise (common random numbers,
:func:`npmdm_cli.study.matrix.noise_seed`), the same discretised filters, RK4 substeps and
reference model. :class:`Memo` computes each once per process, keyed on the numbers that
determine it (the callers: :mod:`npmdm_cli.study.packing`, :mod:`npmdm_cli.study.records`,
:mod:`npmdm_cli.config.sections`). Standard library only, so that the configuration can
use it too.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Generic, TypeVar

T = TypeVar("T")


class Memo(Generic[T]):
    """A thread-safe least-recently-used cache of at most ``maxsize`` values by key.

    ``get(key, compute)`` returns the cached value of ``key`` or stores ``compute()``; an
    exception in ``compute`` is raised and nothing is stored. ``hits`` and ``misses``
    count the calls.
    """

    def __init__(self, maxsize: int) -> None:
        self.maxsize = maxsize
        self._data: OrderedDict[Hashable, T] = OrderedDict()
        self._lock = threading.Lock()
        self.hits = self.misses = 0

    def get(self, key: Hashable, compute: Callable[[], T]) -> T:
        with self._lock:
            if key in self._data:
                self._data.move_to_end(key)
                self.hits += 1
                return self._data[key]
            self.misses += 1
        value = compute()
        with self._lock:
            self._data[key] = value
            self._data.move_to_end(key)
            while len(self._data) > self.maxsize:
                self._data.popitem(last=False)
        return value

    def clear(self) -> None:
        with self._lock:
            self._data.clear()
            self.hits = self.misses = 0


def per_object(memo: Memo, obj: object, make: Callable[[object], T]) -> T:
    """``make(obj)``, computed once per object while ``memo`` holds it, keyed by ``id``.

    The entry holds ``obj`` itself, so no other object can take its ``id`` while the entry
    is there: an ``id`` found in ``memo`` is ``obj``'s. For immutable objects only.
    """
    return memo.get(id(obj), lambda: (obj, make(obj)))[1]


#: The JSON of the last few models :func:`json_key` was asked for (:func:`per_object`).
_JSON: Memo[tuple[object, str]] = Memo(64)


def json_key(model) -> str:
    """``model.model_dump_json()`` of an immutable (frozen) pydantic model, as a memo key.

    The keys of this module's memos name a model by its JSON; every run of a sweep asks
    for the JSON of the same few objects (the resolved plant and design model, shared by
    :meth:`~npmdm_cli.config.sections.ModelSpec.resolved`; a scenario's reference and
    estimator, shared by its controllers) several times, ~0.03 ms each. Made once per
    object.
    """
    return per_object(_JSON, model, lambda m: m.model_dump_json())
