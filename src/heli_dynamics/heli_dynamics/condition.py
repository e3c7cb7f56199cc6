"""Flight conditions a trim is asked for (SI units, radians, paper axes)."""
from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

HOVER, BODY_VELOCITY, AIRSPEED, GROUND_VELOCITY = ('hover', 'body_velocity', 'airspeed',
                                                   'ground_velocity')
KINDS = (HOVER, BODY_VELOCITY, AIRSPEED, GROUND_VELOCITY)
#: The envelope a trim is searched in, checked before any iteration: speed [m/s] (twice
#: the X-Cell's top speed of about 25 m/s, [G15]) and turn rate [rad/s] (a 2 s turn).
MAX_SPEED = 50.0
MAX_TURN_RATE = math.pi
#: Highest height of the c.g. above the ground [m] a trim or a start may ask for.
MAX_ALTITUDE = 1000.0


@dataclass(frozen=True)
class FlightCondition:
    """A steady flight to trim at, in the paper's axes (body FRD, earth NED), SI units.

    * ``hover``: zero velocity over the ground, zero rates (nose into the wind, if any);
    * ``body_velocity``: body velocities (u, v, w) relative to the air, as eq. (26),
      heading north, zero rates;
    * ``airspeed``: speed through the air with its flight-path angle (> 0 climbs, -90 to
      +90 deg: vertical climb and descent included), sideslip (the direction of flight
      through the air from the nose, in the horizontal plane: > 0 to the right, any
      angle: 90 deg is sideways, 180 deg rearward) and turn rate (> 0 turns right),
      heading north at the trim instant;
    * ``ground_velocity``: velocity over the ground (v_n, v_e, v_d), with the sideslip as
      above (0: the nose points where the vehicle moves through the air).

    ``wind_n, wind_e, wind_d`` [m/s] is the steady wind (NED, where the air goes) and
    ``altitude`` [m] the height of the c.g. above the ground: 0 (the default) trims out of
    ground effect at the field elevation.
    """

    kind: str = HOVER
    u: float = 0.0
    v: float = 0.0
    w: float = 0.0
    airspeed: float = 0.0
    flight_path_angle: float = 0.0
    sideslip: float = 0.0
    turn_rate: float = 0.0
    v_n: float = 0.0
    v_e: float = 0.0
    v_d: float = 0.0
    wind_n: float = 0.0
    wind_e: float = 0.0
    wind_d: float = 0.0
    altitude: float = 0.0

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
    def ground_velocity(cls, v_n: float, v_e: float = 0.0, v_d: float = 0.0,
                        sideslip: float = 0.0) -> 'FlightCondition':
        """Given velocity over the ground, NED [m/s], and sideslip [rad]."""
        return cls(GROUND_VELOCITY, v_n=v_n, v_e=v_e, v_d=v_d, sideslip=sideslip)

    def with_air(self, wind_ned=(0.0, 0.0, 0.0), altitude: float = 0.0) -> 'FlightCondition':
        """The same condition in a steady wind (NED [m/s]) at a height above the ground [m]."""
        wind_n, wind_e, wind_d = (float(value) for value in wind_ned)
        return replace(self, wind_n=wind_n, wind_e=wind_e, wind_d=wind_d, altitude=float(altitude))

    @property
    def wind(self) -> tuple:
        """The steady wind (north, east, down) [m/s]."""
        return (self.wind_n, self.wind_e, self.wind_d)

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
        if not 0.0 <= self.altitude <= MAX_ALTITUDE:
            raise ValueError(f'altitude must be 0 (out of ground effect) to {MAX_ALTITUDE:g} m, '
                             f'got {self.altitude}')
        if self.turn_rate != 0.0 and any(self.wind):
            raise ValueError('a turn is steady only relative to the air: trim it without wind '
                             '(the states relative to the air are the same)')

    @property
    def speed(self) -> float:
        """Speed through the air [m/s]."""
        if self.kind == AIRSPEED:
            return self.airspeed
        if self.kind == BODY_VELOCITY:
            return math.hypot(self.u, self.v, self.w)
        ground = (0.0, 0.0, 0.0) if self.kind == HOVER else (self.v_n, self.v_e, self.v_d)
        return math.hypot(*(g - w for g, w in zip(ground, self.wind)))

    def outside_envelope(self) -> str | None:
        """Why a valid condition lies outside the envelope trims are searched in, or None."""
        speed = self.speed
        if speed > MAX_SPEED:
            return f'speed {speed:.4g} m/s is outside the envelope (at most {MAX_SPEED:g} m/s)'
        if math.hypot(*self.wind) > MAX_SPEED:
            return f'wind {math.hypot(*self.wind):.4g} m/s is beyond {MAX_SPEED:g} m/s'
        if abs(self.turn_rate) > MAX_TURN_RATE:
            return (f'turn rate {self.turn_rate:.4g} rad/s is outside the envelope (at most '
                    f'{MAX_TURN_RATE:.4g} rad/s)')
        return None

    def describe(self) -> str:
        """Short human description, degrees for angles, to 4 decimals."""
        def num(value):
            return f'{round(value, 4) + 0.0:g}'   # + 0.0: no "-0" for a tiny negative value
        if self.kind == HOVER:
            text = 'hover'
        elif self.kind == BODY_VELOCITY:
            text = f'body velocity u={num(self.u)} v={num(self.v)} w={num(self.w)} m/s'
        elif self.kind == GROUND_VELOCITY:
            text = (f'ground velocity n={num(self.v_n)} e={num(self.v_e)} d={num(self.v_d)} m/s, '
                    f'sideslip {num(math.degrees(self.sideslip))} deg')
        else:
            text = (f'airspeed {num(self.airspeed)} m/s, '
                    f'climb {num(math.degrees(self.flight_path_angle))} deg, '
                    f'sideslip {num(math.degrees(self.sideslip))} deg, '
                    f'turn {num(math.degrees(self.turn_rate))} deg/s')
        if any(self.wind):
            text += f', wind n={num(self.wind_n)} e={num(self.wind_e)} d={num(self.wind_d)} m/s'
        if self.altitude > 0.0:
            text += f', {num(self.altitude)} m above the ground'
        return text


#: The number fields of a flight condition, in declaration order (the message has the same).
FIELDS = tuple(f.name for f in fields(FlightCondition) if f.name != 'kind')
