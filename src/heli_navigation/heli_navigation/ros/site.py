"""Where the sim flies, as the nodes that read its sensors must know it: the parameters
the sim has too (``parameter_set``, ``origin_latitude_deg``, ``origin_longitude_deg``,
``geoid_height``, ``magnetic_date``: the same names and defaults, which must match the
sim's), declared read-only, and what follows from them."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from heli_dynamics.params import HeliParams, ParameterError, load_params
from heli_dynamics.sensors.gnss import Origin
from heli_dynamics.sensors.magnetometer import earth_field
from heli_dynamics.sensors.suite import DEFAULT_DATE, DEFAULT_ORIGIN_DEG, config_from_settings
from heli_ros.parameters import declare


@dataclass(frozen=True)
class Site:
    """The parameter set (field elevation, temperature offset, g), the NED origin and the
    IGRF-14 field there [T, NED]."""

    params: HeliParams
    origin: Origin
    field_ned: np.ndarray


def declare_site(node) -> Site:
    """Declare the site's parameters on ``node`` and return its :class:`Site`; SystemExit
    naming the node and the reason for a value that cannot be one."""
    def fixed(name, value, text, **options):
        return declare(node, name, value, text, read_only=True, **options)

    parameter_set = fixed('parameter_set', 'gavrilets', "the sim's parameter set (field "
                          'elevation and temperature offset)')
    settings = {
        'origin_latitude_deg': fixed('origin_latitude_deg', DEFAULT_ORIGIN_DEG[0],
                                     "latitude of the NED origin [deg] (the sim's)",
                                     float_range=(-90.0, 90.0)),
        'origin_longitude_deg': fixed('origin_longitude_deg', DEFAULT_ORIGIN_DEG[1],
                                      "longitude of the NED origin [deg] (the sim's)",
                                      float_range=(-180.0, 180.0)),
        'geoid_height': fixed('geoid_height', 0.0, "geoid above the ellipsoid at the origin "
                              "[m] (the sim's)", float_range=(-200.0, 200.0)),
        'magnetic_date': fixed('magnetic_date', DEFAULT_DATE.isoformat(),
                               "date of the IGRF-14 field (YYYY-MM-DD, the sim's)"),
        # the sensors' own settings are the sim's business: these are only checked
        'sensor_noise': True, 'sensor_seed': 0, 'mag_hard_iron': [0.0, 0.0, 0.0]}
    try:
        params = load_params(parameter_set)
        config = config_from_settings(settings, {})
    except (ParameterError, ValueError) as err:
        raise SystemExit(f'{node.get_name()}: {err}') from None
    origin = Origin(config.latitude, config.longitude,
                    params.field_elevation + config.geoid_height)
    return Site(params, origin, earth_field(origin.latitude, origin.longitude, origin.height,
                                            config.date))
