# calibration tool: see issue 3
