"""Replicas of a run: the same run with 1e-6 N more load-cell noise, seeded 1 to n apart (the
scenario's `replica`), and what they show together: how an outcome near an edge is stated
(docs/reproducibility.md).
"""

from __future__ import annotations

from dataclasses import dataclass

from biped_sim.sim.run import RunResult
from biped_sim.sweeping.pool import Job, run_many

REPLICAS = 8
"""Replicas of an edge's run, unless a claim says otherwise."""


def replicas(job: Job, n: int = REPLICAS) -> list[Job]:
    """The job's replicas 1 to `n`."""
    scenario, overrides, controller = job
    return [(scenario, overrides | {"replica": k}, controller) for k in range(1, n + 1)]


@dataclass(frozen=True)
class Spread:
    """Replicas' outcomes: how many fell and when, and how many met their criterion."""

    results: list[RunResult]

    @property
    def falls(self) -> list[float]:
        """[s] the moments of the replicas that fell, in order."""
        return sorted(
            r.fell_at_s for r in self.results if r.outcome == "fell" and r.fell_at_s is not None
        )

    @property
    def successes(self) -> int:
        return sum(r.success for r in self.results)

    def text(self) -> str:
        """The spread in words: "falls in 8 of 8, at 8.1-10.9 s", or "meets its criterion in 5
        of 8 (3 fall, at 40.2-55.1 s)"."""
        n, falls = len(self.results), self.falls
        if len(falls) == n:
            return f"falls in {n} of {n}, at {falls[0]:.1f}-{falls[-1]:.1f} s"
        out = f"meets its criterion in {self.successes} of {n}"
        return out + (f" ({len(falls)} fall, at {falls[0]:.1f}-{falls[-1]:.1f} s)" if falls else "")


def spread(job: Job, n: int = REPLICAS, workers: int | None = None) -> Spread:
    """Run the job's replicas 1 to `n` in processes."""
    return Spread(run_many(replicas(job, n), workers))
