"""fmcwnet: signal processing for networks of FMCW anti-drone radars.

- :mod:`fmcwnet.detection` — Choi et al. 2018: smoothed 3D autocorrelation + MUSIC, FFT + CFAR.
- :mod:`fmcwnet.calibration` — Nowak et al. 2019: network north calibration with a friend drone.
"""

from ._core import __version__
from .errors import InputError
from . import calibration, detection
from .calibration import *  # noqa: F401,F403
from .detection import *  # noqa: F401,F403

__all__ = ["__version__", "InputError", "calibration", "detection"]
__all__ += calibration.__all__
__all__ += detection.__all__
