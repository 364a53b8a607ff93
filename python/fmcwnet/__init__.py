"""fmcwnet: signal processing for networks of FMCW anti-drone radars.

- :mod:`fmcwnet.detection` — Choi et al. 2018: smoothed 3D autocorrelation + MUSIC, FFT + CFAR.
- :mod:`fmcwnet.calibration` — Nowak et al. 2019: network north calibration with a friend drone.
- :mod:`fmcwnet.recording` — a radar's frame stream on disk (HDF5, .npy, raw int16, TI DCA1000).
- :mod:`fmcwnet.streaming` — frames -> detector -> per-radar tracker -> plots (``detect_stream``).
- :mod:`fmcwnet.asterix` — plots as ASTERIX CAT048 / CAT010 / CAT034 (libasterix).
"""

from ._core import __version__
from .errors import InputError
from . import calibration, detection, recording, streaming
from .calibration import *  # noqa: F401,F403
from .detection import *  # noqa: F401,F403

__all__ = ["__version__", "InputError", "calibration", "detection", "recording", "streaming"]
__all__ += calibration.__all__
__all__ += detection.__all__
