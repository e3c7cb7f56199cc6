# One mode of a linear model: an eigenvalue (one per complex pair) and its shape.

string name                 # e.g. "heave", "phugoid", "pitch rotor-fuselage", "dutch roll", "spiral"

float64 real                # [1/s] real part of the eigenvalue
float64 imag                # [rad/s] imaginary part (>= 0; the conjugate is implied)
float64 damping_ratio       # [-] -real/|lambda|, signed as MATLAB's damp: < 0 when unstable
float64 natural_frequency   # [rad/s] |lambda|
float64 time_constant       # [s] 1/|real| (NaN when real == 0)
float64 period              # [s] 2 pi / imag for an oscillation, NaN for a real mode
float64 time_to_half        # [s] ln 2 / -real when stable, NaN otherwise
float64 time_to_double      # [s] ln 2 / real when unstable, NaN otherwise

string[] dominant_states    # states of largest participation factor |l_i r_i| (unit-free), largest first
float64[] shape_magnitude   # |eigenvector| per state of the report's model, in state_names order, scaled
                            # as the paper's eqs. (64)-(65): velocities over Omega R, rates over Omega,
                            # angles and flapping in rad; the largest is 1
float64[] shape_phase       # [rad] phase per state, relative to the largest component
