"""Re-ID data sets rendered from the simulator's own people (identities, stage, shots, files)."""
