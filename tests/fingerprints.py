"""The runs of the machine-independence test (test_same_numbers): each reaches some of a run's
code paths; `python tests/fingerprints.py OUT.json` writes each run's summary (less its wall-clock
timings) and a SHA-256 digest of each recorded series, for the test to compare between processes
that differ only in the CPU-dispatch settings of their environment."""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from biped_sim.sweeping.pool import run_job

EXAMPLE = str(Path(__file__).parents[1] / "examples" / "cop_stepper.toml")
RUNS: dict[str, tuple[str, dict[str, Any], str | None]] = {
    # the two-link model: eq. (2) with the paper's gravity term, a constant force and noise
    "pendulum": ("pendulum", {"seconds": 3.0, "noise_n": 0.2}, None),
    # the two-link tuner (`tuning`), a push
    "pendulum_tuned": (
        "pendulum",
        {"seconds": 3.0, "tuning.enabled": True, "push.impulse_ns": [0.05, 0.0, 0.0]},
        None,
    ),
    "stand": ("stand", {"seconds": 2.0, "noise_n": 0.5}, None),
    # both phases, noise and the cell filter, a push, a fault, the gain keeping on a payload
    "walk": (
        "flat",
        {
            "seconds": 5.0,
            "slope_deg": -5.0,
            "payload_kg": 1.0,
            "noise_n": 1.0,
            "seed": 3,
            "tuning.enabled": True,
            "push.impulse_ns": [0.0, 0.3, 0.0],
            "push.start_s": 2.5,
            "faults": [{"cell": 2, "kind": "spikes", "magnitude_n": 2.0, "rate_hz": 20.0}],
        },
        None,
    ),
    # the `[hardware]` keys: geared drives, latency, encoders, sampled cells through an ADC
    "walk_hardware": (
        "uphill_5deg",
        {
            "seconds": 4.0,
            "hardware.actuators": "geared",
            "hardware.latency_s": 0.002,
            "hardware.encoder_counts": 4096,
            "hardware.load_cell_rate_hz": 500.0,
            "hardware.adc_bits": 12,
        },
        None,
    ),
    # the sagittal CoP mode, a cross-slope with torsional friction, the hip swing's grip
    "walk_grip": (
        "flat",
        {"seconds": 4.0, "cross_slope_deg": 4.0, "physics.torsion_m": 0.005},
        "walk_grip",
    ),
    # a controller of one's own (type = "python")
    "python": ("flat", {"seconds": 2.0}, EXAMPLE),
}
TIMINGS = ("wall_s", "compile_s", "physics_s")


def digest(values: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(values).tobytes()).hexdigest()[:16]


def fingerprint(job: tuple[str, dict[str, Any], str | None]) -> dict[str, Any]:
    result = run_job(job)
    summary = {k: v for k, v in result.summary.as_dict().items() if k not in TIMINGS}
    series = {name: digest(values) for name, values in sorted(result.series.items())}
    return {"summary": summary, "series": series}


def main(out: str) -> None:
    prints = {name: fingerprint(job) for name, job in RUNS.items()}
    with open(out, "w") as f:
        json.dump(prints, f, indent=1, sort_keys=True, default=str)


if __name__ == "__main__":
    main(sys.argv[1])
