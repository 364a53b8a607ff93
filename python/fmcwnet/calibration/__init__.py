"""calibration"""

__all__: list = []
