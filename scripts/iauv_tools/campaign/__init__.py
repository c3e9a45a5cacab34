"""Campaigns: Monte Carlo sweeps of the mission on Dask (`scripts/iauv campaign`, README "Campaigns")."""
