"""Frequency-domain analysis: linear models about the static point, FRFs, modes, output PSDs in closed form.

* :mod:`magspring.spectral.linear`: :func:`linearise` any system into a :class:`LinearModel` (state space with
  the road or base displacement as input), its :meth:`~LinearModel.frf` and :meth:`~LinearModel.modes`;
* :mod:`magspring.spectral.response`: :func:`road_response` on an ISO 8608 road at a speed (any waviness),
  :func:`white_noise_response` to a white base acceleration, :func:`profile_response` through a measured
  profile's PSD: output PSDs, RMS values, ISO 2631-1 a_w and mean powers, with the road bound and the band deficit;
* :mod:`magspring.spectral.equivalent`: Gaussian statistical linearisation of the magnetic spring and the
  nonlinear dampers, with its validity check (:func:`equivalent_linearisation`, :func:`equivalent_white_noise`);
* :mod:`magspring.spectral.batch`: :func:`quarter_car_grid`, a whole (level, speed) grid of a quarter car at once;
* :mod:`magspring.spectral.body`: the half and the full car with one input per tyre contact.

PSD convention: one-sided, per Hz (per cycle/m for ISO 8608's G_d(n)).
"""

from magspring.spectral.batch import quarter_car_grid
from magspring.spectral.equivalent import (
    EXCEEDANCE_LIMIT,
    EquivalentResult,
    equivalent_linearisation,
    equivalent_white_noise,
)
from magspring.spectral.linear import LinearModel, linearise, modal_table
from magspring.spectral.response import (
    SpectralResponse,
    frequency_grid,
    lyapunov_variances,
    profile_response,
    road_response,
    white_noise_response,
)

__all__ = ["EXCEEDANCE_LIMIT", "EquivalentResult", "LinearModel", "SpectralResponse", "equivalent_linearisation",
           "equivalent_white_noise", "frequency_grid", "linearise", "lyapunov_variances", "modal_table",
           "profile_response", "quarter_car_grid", "road_response", "white_noise_response"]
