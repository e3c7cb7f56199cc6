"""ROS-free core of the linearizer node: requests in, replies out, models cached."""
from __future__ import annotations

from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import ParameterError, load_params
from heli_dynamics.trim import TrimResult, find_trim


class TrimServer:
    """Trims at requested conditions; one model per parameter set, built once."""

    def __init__(self, default_set: str = 'gavrilets'):
        self.default_set = default_set
        self._models = {}

    def model(self, parameter_set: str) -> XCellModel:
        """The model of a parameter set (``''`` = the default); ParameterError if unusable."""
        name = parameter_set or self.default_set
        if name not in self._models:
            self._models[name] = XCellModel(load_params(name))
        return self._models[name]

    def trim(self, fields: dict, parameter_set: str) -> TrimResult:
        """Trim at a condition given as message fields (see heli_msgs_py.condition)."""
        values = dict(fields)
        condition = FlightCondition(values.pop('kind'), **values)
        try:
            model = self.model(parameter_set)
        except ParameterError as err:
            return TrimResult(False, str(err), condition, [], [])
        return find_trim(model, condition)
