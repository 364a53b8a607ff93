# Type stubs of the compiled _core module. Each concept keeps its own section.
__version__: str

# --- calibration (Nowak 2019) ---

# --- detection (Choi 2018) ---
