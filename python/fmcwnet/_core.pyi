# Type stubs of the compiled _core module. Each binding file keeps its own section.
__version__: str

# --- calibration (bind_calibration.cpp) ---

# --- calibration batch (bind_calibration_batch.cpp) ---

# --- detection (bind_detection.cpp) ---

# --- detection fft (bind_detection_fft.cpp) ---
