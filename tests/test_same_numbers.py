"""The same numbers on every machine (docs/reproducibility.md): the runs of `fingerprints.py`,
which reach every code path of a run, give bit-identical summaries and recorded series whatever
kernel OpenBLAS picks, with numpy's SIMD dispatch cut, and with numba compiling for this
machine's CPU instead of the package's generic x86-64 one (`biped_sim.jit`). Each setting runs in a subprocess of its own; this process's environment (an
`OPENBLAS_CORETYPE` the machine pins, say) is never changed, and the first process inherits it."""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest

SCRIPT = Path(__file__).with_name("fingerprints.py")
REQUIRES = {  # OpenBLAS's x86-64 kernels and the CPU flags each needs (/proc/cpuinfo)
    "Prescott": set(),
    "Sandybridge": {"avx"},
    "Haswell": {"avx2", "fma"},
    "Zen": {"avx2", "fma"},
    "SkylakeX": {"avx512f", "avx512cd", "avx512bw", "avx512dq", "avx512vl"},
}


def cpu_flags() -> set[str]:
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return set()
    line = next((x for x in text.splitlines() if x.startswith("flags")), "")
    return set(line.partition(":")[2].split())


def numpy_dispatch() -> str:
    """numpy's dispatched CPU targets beyond its baseline: all of them cut."""
    from numpy._core._multiarray_umath import __cpu_dispatch__

    return " ".join(__cpu_dispatch__)


def settings() -> dict[str, dict[str, str]]:
    """The environments compared with the machine's own (the empty change)."""
    flags = cpu_flags()
    out = {"own": {}}
    out |= {
        f"openblas_{k.lower()}": {"OPENBLAS_CORETYPE": k}
        for k, need in REQUIRES.items()
        if need <= flags
    }
    out["numpy_dispatch_cut"] = {"NPY_DISABLE_CPU_FEATURES": numpy_dispatch()}
    out["numba_host_cpu"] = {"NUMBA_CPU_NAME": "host"}
    return out


SETTINGS = settings()
pytestmark = [
    pytest.mark.skipif(platform.machine() != "x86_64", reason="the kernels compared are x86-64's"),
    pytest.mark.slow,
]


def fingerprint(name: str, change: dict[str, str], tmp: Path) -> dict[str, Any]:
    out = tmp / f"{name}.json"
    env = os.environ | change
    if "NUMBA_CPU_NAME" in change:  # numba caches per CPU name; a scratch cache keeps ours clean
        env["BIPED_SIM_NUMBA_CACHE"] = str(tmp / "numba")
    command = [sys.executable, str(SCRIPT), str(out)]
    done = subprocess.run(command, check=False, env=env, capture_output=True, text=True)
    assert done.returncode == 0, f"{name}: {done.stderr[-2000:]}"
    prints: dict[str, Any] = json.loads(out.read_text())
    return prints


@pytest.fixture(scope="module")
def prints(tmp_path_factory: pytest.TempPathFactory) -> dict[str, dict[str, Any]]:
    tmp = tmp_path_factory.mktemp("fingerprints")
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        done = {
            name: pool.submit(fingerprint, name, change, tmp) for name, change in SETTINGS.items()
        }
        return {name: future.result() for name, future in done.items()}


def differences(a: dict[str, Any], b: dict[str, Any]) -> list[str]:
    """The runs' summary keys and series whose values differ (compared as JSON text, so that
    NaN equals NaN)."""
    out = []
    for run in a:
        for part in ("summary", "series"):
            for key in a[run][part]:
                if json.dumps(a[run][part][key]) != json.dumps(b[run][part].get(key)):
                    out.append(f"{run}.{part}.{key}")
    return out


@pytest.mark.parametrize("setting", [s for s in SETTINGS if s != "own"])
def test_every_run_is_bit_identical(setting: str, prints: dict[str, dict[str, Any]]) -> None:
    own, other = prints["own"], prints[setting]
    assert own.keys() == other.keys()
    assert differences(own, other) == [], f"{setting} {SETTINGS[setting]}"


def test_the_runs_reach_every_path(prints: dict[str, dict[str, Any]]) -> None:
    """Both robots and both walking phases ran; the pushes, faults, noise, hardware keys, gain
    keeping and sagittal CoP mode are in the runs' own settings (fingerprints.RUNS)."""
    own = prints["own"]
    assert {run["summary"]["model_kind"] for run in own.values()} == {"pendulum", "biped"}
    walk = own["walk"]["summary"]
    assert walk["steps"] >= 3 and walk["noise_n"] > 0
    assert own["walk_hardware"]["summary"]["hardware"]["actuators"] == "geared"
