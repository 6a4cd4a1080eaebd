"""Experiments over many runs: sweeps, the report, the benchmark, the departures table."""
