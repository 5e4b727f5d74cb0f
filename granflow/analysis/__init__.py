"""Analyses built on granflow's components (single grain on a vibrating base, sweeps, plots)."""
