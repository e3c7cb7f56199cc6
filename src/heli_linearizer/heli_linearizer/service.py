"""ROS-free core of the linearizer node: requests in, replies out, models and answers cached.

Thread-safe: the node serves concurrent callers from a multi-threaded executor. Each
model and each answer is computed once: a request identical to one being computed
waits for that result instead of computing it again. Both caches are bounded (least
recently used dropped first), and a model is keyed by the content of the files it was
read from, so a parameter file that changes is read again.

A request names its parameter set: empty for the server's default (the operator's
choice, any file), else an installed set or a YAML file inside ``allowed_dirs``.
"""
from __future__ import annotations

import threading
from collections import OrderedDict
from concurrent.futures import Future
from pathlib import Path

import numpy as np

from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import ParameterError, fingerprint, load_params
from heli_dynamics.trim import TrimResult, find_trim

from .linearize import check_form, in_form, linearize

#: Models kept (one per parameter-set content).
MODEL_CACHE_SIZE = 8
#: Answers kept (trims and linear models).
ANSWER_CACHE_SIZE = 256


class _Cache:
    """Bounded least-recently-used store whose values are computed once per key."""

    def __init__(self, size: int):
        self.size = size
        self._values: OrderedDict = OrderedDict()
        self._running: dict[object, Future] = {}
        self._lock = threading.Lock()

    def __len__(self) -> int:
        return len(self._values)

    def get(self, key, compute):
        """The value of ``key``, computing it with ``compute()`` if no one has; callers
        of a key being computed wait for it (and get its exception, if it raised)."""
        with self._lock:
            if key in self._values:
                self._values.move_to_end(key)
                return self._values[key]
            waiting = self._running.get(key)
            if waiting is None:
                running: Future = Future()
                self._running[key] = running
        if waiting is not None:
            return waiting.result()
        try:
            value = compute()
        except BaseException as err:
            with self._lock:
                del self._running[key]
            running.set_exception(err)
            raise
        with self._lock:
            del self._running[key]
            self._values[key] = value
            while len(self._values) > self.size:
                self._values.popitem(last=False)
        running.set_result(value)
        return value


class TrimServer:
    """Trims and linearizes at requested conditions; one model per parameter-set content."""

    def __init__(self, default_set: str = 'gavrilets', allowed_dirs=()):
        self.default_set = default_set
        self.allowed_dirs = tuple(Path(d) for d in allowed_dirs)
        self._models = _Cache(MODEL_CACHE_SIZE)
        self._answers = _Cache(ANSWER_CACHE_SIZE)

    def model_of(self, parameter_set: str) -> tuple[tuple, XCellModel]:
        """(content key, model) of a parameter set (``''`` = the default); ParameterError
        if it is unusable or, for a named one, not allowed."""
        source, dirs = ((self.default_set, None) if not parameter_set
                        else (parameter_set, self.allowed_dirs))
        key = fingerprint(source, dirs)
        return key, self._models.get(key, lambda: XCellModel(load_params(source, dirs)))

    def model(self, parameter_set: str) -> XCellModel:
        """The model of a parameter set (see :meth:`model_of`)."""
        return self.model_of(parameter_set)[1]

    def trim(self, fields: dict, parameter_set: str) -> TrimResult:
        """Trim at a condition given as message fields (see heli_msgs_py.condition)."""
        condition = FlightCondition.from_fields(fields)
        try:
            key, model = self.model_of(parameter_set)
        except ParameterError as err:
            return TrimResult(False, str(err), condition, np.zeros(0), np.zeros(0))
        return self._answers.get(('trim', key, condition), lambda: find_trim(model, condition))

    def linearize(self, fields: dict, parameter_set: str, form: str):
        """(trim result, linear model in ``form`` or None when the trim failed).

        Raises ValueError for an unknown form.
        """
        form = check_form(form)
        trim = self.trim(fields, parameter_set)
        if not trim.success:
            return trim, None
        key, model = self.model_of(parameter_set)
        return trim, self._answers.get(('linearize', key, trim.condition, form),
                                       lambda: in_form(linearize(model, trim), form))
