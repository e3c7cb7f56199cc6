"""ROS-free core of the linearizer node: requests in, replies out, models and answers cached.

Thread-safe: the node serves concurrent callers from a multi-threaded executor, so the
caches are guarded by one lock and each answer is computed at most once per
(parameter set, condition, form).
"""
from __future__ import annotations

import threading

import numpy as np

from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import ParameterError, load_params
from heli_dynamics.trim import TrimResult, find_trim

from .linearize import check_form, in_form, linearize

#: Answers kept per cache (oldest dropped first).
CACHE_SIZE = 256


class TrimServer:
    """Trims and linearizes at requested conditions; one model per parameter set."""

    def __init__(self, default_set: str = 'gavrilets'):
        self.default_set = default_set
        self._models: dict[str, XCellModel] = {}
        self._answers: dict[tuple, object] = {}
        self._lock = threading.Lock()

    def model(self, parameter_set: str) -> XCellModel:
        """The model of a parameter set (``''`` = the default); ParameterError if unusable."""
        name = parameter_set or self.default_set
        with self._lock:
            if name not in self._models:
                self._models[name] = XCellModel(load_params(name))
            return self._models[name]

    def _cached(self, key, compute):
        with self._lock:
            if key in self._answers:
                return self._answers[key]
        value = compute()
        with self._lock:
            if len(self._answers) >= CACHE_SIZE:
                self._answers.pop(next(iter(self._answers)))
            self._answers[key] = value
        return value

    def trim(self, fields: dict, parameter_set: str) -> TrimResult:
        """Trim at a condition given as message fields (see heli_msgs_py.condition)."""
        condition = FlightCondition.from_fields(fields)
        try:
            model = self.model(parameter_set)
        except ParameterError as err:
            return TrimResult(False, str(err), condition, np.zeros(0), np.zeros(0))
        key = ('trim', parameter_set or self.default_set, condition)
        return self._cached(key, lambda: find_trim(model, condition))

    def linearize(self, fields: dict, parameter_set: str, form: str):
        """(trim result, linear model in ``form`` or None when the trim failed).

        Raises ValueError for an unknown form.
        """
        form = check_form(form)
        trim = self.trim(fields, parameter_set)
        if not trim.success:
            return trim, None
        model = self.model(parameter_set)
        key = ('linearize', parameter_set or self.default_set, trim.condition, form)
        return trim, self._cached(key, lambda: in_form(linearize(model, trim), form))
