"""Streaming: a recording's frames -> detector -> per-radar tracker -> plots (docs/tracking.md).

- :func:`detect_stream`: the plots of one recording (what ``fmcwnet detect-stream`` writes).
- :func:`iter_plots`: the same, frame by frame, from an open recording.
- :class:`PlotRow`, :class:`PlotWriter`: the plots CSV (``calibrate`` reads it as it is).
"""

from .plots import PLOT_COLUMNS, PlotRow, PlotWriter, write_plot_rows
from .stream import StreamStats, as_tracker_options, detect_stream, iter_plots

__all__ = ["detect_stream", "iter_plots", "as_tracker_options", "StreamStats", "PlotRow", "PlotWriter",
           "PLOT_COLUMNS", "write_plot_rows"]
