"""The paper's published linear models, eigenvalues and component derivatives (reference data).

Copied from the paper (Budiyono, Sudiyanto, Lesmana), not produced by this code:
eqs. (62)-(63) hover and (66)-(67) forward flight, Tables 10, 11, 14, 15 (eigenvalues)
and Tables 2-9 (component derivatives). Hover matrices carry the flapping states
(``u w q theta a1s`` and ``v p r phi b1s``); the forward-flight A matrices are the
4-state quasi-static form (flapping eliminated).

Slips kept as printed: the forward longitudinal B of eq. (66) has five rows, the last
(``0 42``, the a1s row of the hover B) does not belong to a 4-state model and is left
out of :data:`MODELS`.
"""
from __future__ import annotations

import numpy as np

HOVER_LONG_A = np.array([[-0.0352, 0, 0.9953, -9.8066, -9.9532],
                         [0, -0.096, 0, 0.0161, 0.0161],
                         [0.0693, 0, -21.5235, 0, 102.4125],
                         [0, 0, 0.997, 0, 0],
                         [0.0032, 0, -1, 0, -10]])
HOVER_LONG_B = np.array([[-0.2063, -41.8033], [124.4615, 0], [1.1691, 903.9850], [0, 0], [0, 42]])
HOVER_LAT_A = np.array([[-0.0698, -0.9953, 0, 9.7771, -9.9529],
                        [0.1212, -40.6551, 0, 0, 193.4487],
                        [0.0708, 0, 0.0001, 0, 0],
                        [0, 1, -0.0016, 0, 0],
                        [0.0032, -1, 0, 0, -10]])
HOVER_LAT_B = np.array([[-4.7246, 41.8026], [-17.2186, 1707.5153], [125.9109, 0], [0, 0], [0, 42]])
FORWARD_LONG_A = np.array([[-0.2339, -0.0072, 0.7432, -9.6060],
                           [-0.1422, -1.8927, 16.5294, 1.9675],
                           [0.3534, -0.2983, -22.0095, 0],
                           [0, 0, 0.9969, 0]])
FORWARD_LONG_B = np.array([[-1.6635, -42.0612], [-149.4974, 0], [37.9729, 905.2517], [0, 0]])
FORWARD_LAT_A = np.array([[-0.3468, -0.7485, -16.5191, 9.576],
                          [-0.2366, -40.7435, 0.1335, 0],
                          [2.5045, 0.1406, -0.976, 0],
                          [0, 1, -0.2048, 0]])
FORWARD_LAT_B = np.array([[-4.8, 42.1], [-17.4, 1709.9], [127.4, 0], [0, 0]])

#: Each published model: equation, trim, state and input names, A, B, eigenvalue table.
MODELS = {
    'hover_longitudinal': {
        'equation': '(62)', 'trim': 'hover', 'form': 'longitudinal', 'quasi_static': False,
        'states': ('u', 'w', 'q', 'theta', 'a1s'), 'inputs': ('delta_coll', 'delta_long'),
        'a': HOVER_LONG_A, 'b': HOVER_LONG_B, 'table': 'Table 10',
        'eigenvalues': (-9.6e-2, complex(-1.55e-2, 1.77e-1), complex(-15.8, 8.32))},
    'hover_lateral': {
        'equation': '(63)', 'trim': 'hover', 'form': 'lateral', 'quasi_static': False,
        'states': ('v', 'p', 'r', 'phi', 'b1s'), 'inputs': ('delta_ped', 'delta_lat'),
        'a': HOVER_LAT_A, 'b': HOVER_LAT_B, 'table': 'Table 11',
        'eigenvalues': (4.54e-2, 1.08e-1, -2.27e-1, -18.9, -31.8)},
    'forward_longitudinal': {
        'equation': '(66)', 'trim': 'forward', 'form': 'longitudinal', 'quasi_static': True,
        'states': ('u', 'w', 'q', 'theta'), 'inputs': ('delta_coll', 'delta_long'),
        'a': FORWARD_LONG_A, 'b': FORWARD_LONG_B, 'table': 'Table 14',
        'eigenvalues': (complex(-1.16e-1, 3.70e-1), -2.12, -21.8)},
    'forward_lateral': {
        'equation': '(67)', 'trim': 'forward', 'form': 'lateral', 'quasi_static': True,
        'states': ('v', 'p', 'r', 'phi'), 'inputs': ('delta_ped', 'delta_lat'),
        'a': FORWARD_LAT_A, 'b': FORWARD_LAT_B, 'table': 'Table 15',
        'eigenvalues': (-1.17e-1, complex(-6e-1, 6.42), -40.7)},
}

#: Tables 2-9: component derivatives (hover, forward flight), in SI units per radian.
#: Keys are (quantity, variable); the paper omits zero vectors, which are not listed here.
DERIVATIVES = {
    ('a1s', 'u'): (0.000322, 0.000232), ('a1s', 'v'): (0.0, 0.0), ('a1s', 'w'): (0.0, 0.000318),
    ('a1s', 'p'): (0.0, 0.0), ('a1s', 'q'): (-0.1, -0.1), ('a1s', 'r'): (0.0, 0.0),
    ('a1s', 'delta_coll'): (0.0, 0.068218), ('a1s', 'delta_ped'): (0.0, 0.0),
    ('a1s', 'delta_lat'): (0.0, 0.0), ('a1s', 'delta_long'): (-4.2, 4.1988),
    ('b1s', 'u'): (0.0, 0.0), ('b1s', 'v'): (0.000322, 0.000259), ('b1s', 'w'): (0.0, 0.0),
    ('b1s', 'p'): (-0.1, -0.1), ('b1s', 'q'): (0.0, 0.0), ('b1s', 'r'): (0.0, 0.0),
    ('b1s', 'delta_coll'): (0.0, 0.003073), ('b1s', 'delta_ped'): (0.0, 0.0),
    ('b1s', 'delta_lat'): (4.2, 4.1988), ('b1s', 'delta_long'): (0.0, 0.0),
    ('T_MR', 'u'): (0.0, 1.315574), ('T_MR', 'v'): (0.0, 0.057189), ('T_MR', 'w'): (0.000335, 14.2086),
    ('T_MR', 'delta_coll'): (1043.6, 1262.5898), ('T_MR', 'delta_ped'): (0.0, 0.0),
    ('T_MR', 'delta_lat'): (0.0, 0.0), ('T_MR', 'delta_long'): (0.0, 0.0),
    ('Q_MR', 'u'): (0.0, -0.001048), ('Q_MR', 'v'): (0.0, -0.000043), ('Q_MR', 'w'): (0.0, -0.292165),
    ('Q_MR', 'delta_coll'): (42.935, 17.094606), ('Q_MR', 'delta_ped'): (0.0, 0.0),
    ('w_i_MR', 'u'): (0.0, -0.055941), ('w_i_MR', 'v'): (0.0, -0.002430),
    ('w_i_MR', 'w'): (-0.000018, 0.223859),
    ('w_i_MR', 'delta_coll'): (29.301, 19.468431), ('w_i_MR', 'delta_ped'): (0.0, 0.0),
    ('w_i_MR', 'delta_lat'): (0.0, 0.0), ('w_i_MR', 'delta_long'): (0.0, 0.0),
    ('T_TR', 'u'): (0.0, 0.13098), ('T_TR', 'v'): (0.0, 0.558553), ('T_TR', 'w'): (0.0, -0.013237),
    ('T_TR', 'p'): (0.0, 0.044684), ('T_TR', 'q'): (0.0, -0.018719), ('T_TR', 'r'): (0.0, -0.508284),
    ('T_TR', 'delta_coll'): (0.0, 0.0), ('T_TR', 'delta_ped'): (38.849, 40.389359),
    ('T_TR', 'delta_lat'): (0.0, 0.0), ('T_TR', 'delta_long'): (0.0, 0.0),
    ('Q_TR', 'u'): (0.0, -0.000053), ('Q_TR', 'v'): (0.0, -0.0026), ('Q_TR', 'w'): (0.0, 0.000005),
    ('Q_TR', 'p'): (0.0, -0.000021), ('Q_TR', 'q'): (0.0, 0.000005), ('Q_TR', 'r'): (0.0, 0.002391),
    ('Q_TR', 'delta_coll'): (0.0, 0.0), ('Q_TR', 'delta_ped'): (0.78383, 0.362617),
    ('v_i_TR', 'u'): (0.0, -0.106211), ('v_i_TR', 'v'): (0.0, 0.383865), ('v_i_TR', 'w'): (0.0, 0.010723),
    ('v_i_TR', 'p'): (0.0, 0.030709), ('v_i_TR', 'q'): (0.0, 0.009618), ('v_i_TR', 'r'): (0.0, -0.349317),
    ('v_i_TR', 'delta_coll'): (0.0, 0.0), ('v_i_TR', 'delta_ped'): (24.592, 25.628783),
}
#: Table of each quantity in the paper.
DERIVATIVE_TABLES = {'a1s': 'Table 2', 'b1s': 'Table 3', 'T_MR': 'Table 4', 'Q_MR': 'Table 5',
                     'w_i_MR': 'Table 6', 'T_TR': 'Table 7', 'Q_TR': 'Table 8', 'v_i_TR': 'Table 9'}
