"""Looking at runs: rerun recordings, plots, videos, the interactive viewer, the display."""
