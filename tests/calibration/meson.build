# tests for calibration
