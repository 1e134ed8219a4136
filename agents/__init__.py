"""Controllers for the AUV environments: NMPC, LOS/PID, SB3 training and evaluation."""
