"""detection"""

__all__: list = []
