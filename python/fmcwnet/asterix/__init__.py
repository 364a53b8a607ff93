"""ASTERIX (EUROCONTROL) plots through libasterix: CAT048 and CAT010 target reports, CAT034 north
markers with the site (docs/formats.md).

- :class:`AsterixPlotWriter`: plots (``fmcwnet.streaming.PlotRow``) -> CAT034 + CAT048 + CAT010.
- :func:`read_asterix_reports`: CAT048 / CAT010 target reports of a file.
- :func:`is_asterix`: does a file hold ASTERIX data blocks (by content)?
"""

from .codec import (CAT010_RANGE_LSB_M, CAT048_RANGE_LSB_M, THETA_LSB_DEG, TIME_LSB_S, AsterixPlotWriter,
                    TargetReport, is_asterix, read_asterix_reports, unwrap_time_of_day)

__all__ = ["AsterixPlotWriter", "TargetReport", "is_asterix", "read_asterix_reports", "unwrap_time_of_day",
           "CAT010_RANGE_LSB_M", "CAT048_RANGE_LSB_M", "THETA_LSB_DEG", "TIME_LSB_S"]
