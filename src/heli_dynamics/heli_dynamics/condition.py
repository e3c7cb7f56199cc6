"""Flight conditions a trim is asked for (SI units, radians, paper axes)."""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

HOVER, BODY_VELOCITY, AIRSPEED = 'hover', 'body_velocity', 'airspeed'
KINDS = (HOVER, BODY_VELOCITY, AIRSPEED)
#: The envelope a trim is searched in, checked before any iteration: speed [m/s] (twice
#: the X-Cell's top speed of about 25 m/s, [G15]) and turn rate [rad/s] (a 2 s turn).
MAX_SPEED = 50.0
MAX_TURN_RATE = math.pi


@dataclass(frozen=True)
class FlightCondition:
    """Hover, body velocities (u, v, w) as eq. (26), or airspeed with flight-path angle,
    sideslip and turn rate (steady turns and helices).

    Velocities [m/s] are relative to still air in body axes (FRD); ``flight_path_angle``
    [rad] > 0 climbs; ``sideslip`` [rad] > 0 has the air coming from the right;
    ``turn_rate`` [rad/s] > 0 turns right (clockwise seen from above).
    """

    kind: str = HOVER
    u: float = 0.0
    v: float = 0.0
    w: float = 0.0
    airspeed: float = 0.0
    flight_path_angle: float = 0.0
    sideslip: float = 0.0
    turn_rate: float = 0.0

    @classmethod
    def hover(cls) -> 'FlightCondition':
        """Hover: zero velocity and rates, eq. (21)."""
        return cls()

    @classmethod
    def body_velocity(cls, u: float, v: float = 0.0, w: float = 0.0) -> 'FlightCondition':
        """Given body velocities [m/s], zero rates, as the paper's eq. (26)."""
        return cls(BODY_VELOCITY, u=u, v=v, w=w)

    @classmethod
    def steady(cls, airspeed: float, flight_path_angle: float = 0.0, sideslip: float = 0.0,
               turn_rate: float = 0.0) -> 'FlightCondition':
        """Steady flight at airspeed [m/s], climb angle, sideslip [rad] and turn rate [rad/s]."""
        return cls(AIRSPEED, airspeed=airspeed, flight_path_angle=flight_path_angle,
                   sideslip=sideslip, turn_rate=turn_rate)

    @classmethod
    def from_fields(cls, values: dict) -> 'FlightCondition':
        """From a dict with ``kind`` and the number fields of :data:`FIELDS`."""
        return cls(values['kind'], **{name: float(values[name]) for name in FIELDS})

    def field_values(self) -> dict:
        """The number fields by name (:data:`FIELDS`), without ``kind``."""
        return {name: getattr(self, name) for name in FIELDS}

    def validate(self) -> None:
        """Raise ValueError naming the field that makes the condition meaningless."""
        if self.kind not in KINDS:
            raise ValueError(f'unknown flight-condition kind {self.kind!r}')
        for name, value in self.field_values().items():
            if not math.isfinite(value):
                raise ValueError(f'{name} must be finite, got {value}')
        if self.airspeed < 0.0:
            raise ValueError(f'airspeed must be >= 0, got {self.airspeed}')
        if abs(self.flight_path_angle) > math.pi / 2:
            raise ValueError(f'flight_path_angle must be within +-90 deg, got {self.flight_path_angle} rad')
        if abs(self.sideslip) >= math.pi / 2:
            raise ValueError(f'sideslip must be within +-90 deg, got {self.sideslip} rad')

    @property
    def speed(self) -> float:
        """Speed through the air [m/s]: the airspeed, or the magnitude of (u, v, w)."""
        return self.airspeed if self.kind == AIRSPEED else math.hypot(self.u, self.v, self.w)

    def outside_envelope(self) -> str | None:
        """Why a valid condition lies outside the envelope trims are searched in, or None."""
        speed = self.speed
        if speed > MAX_SPEED:
            return f'speed {speed:.4g} m/s is outside the envelope (at most {MAX_SPEED:g} m/s)'
        if abs(self.turn_rate) > MAX_TURN_RATE:
            return (f'turn rate {self.turn_rate:.4g} rad/s is outside the envelope (at most '
                    f'{MAX_TURN_RATE:.4g} rad/s)')
        return None

    def describe(self) -> str:
        """Short human description, degrees for angles, to 4 decimals."""
        def num(value):
            return f'{round(value, 4) + 0.0:g}'   # + 0.0: no "-0" for a tiny negative value
        if self.kind == HOVER:
            return 'hover'
        if self.kind == BODY_VELOCITY:
            return f'body velocity u={num(self.u)} v={num(self.v)} w={num(self.w)} m/s'
        return (f'airspeed {num(self.airspeed)} m/s, '
                f'climb {num(math.degrees(self.flight_path_angle))} deg, '
                f'sideslip {num(math.degrees(self.sideslip))} deg, '
                f'turn {num(math.degrees(self.turn_rate))} deg/s')


#: The number fields of a flight condition, in declaration order (the message has the same).
FIELDS = tuple(f.name for f in fields(FlightCondition) if f.name != 'kind')
