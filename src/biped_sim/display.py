"""What this machine draws with: the OpenGL backend of MuJoCo's offscreen renderer (`MUJOCO_GL`)
and whether a display exists for the interactive viewer.

MuJoCo fixes its backend when `mujoco` is first imported, so `biped_sim` sets `MUJOCO_GL` on its
own import, and only when the user has not; a command that draws nothing turns it off
(`skip_gl`), which spares MuJoCo's import the GL libraries.
"""

from __future__ import annotations

import glob
import os
import sys
import warnings
from collections.abc import Mapping, Sequence

from biped_sim.errors import ConfigError

USER_GL = os.environ.get("MUJOCO_GL")
"""`MUJOCO_GL` as the user left it, before `choose_gl`."""
INSTALL_HINT = (
    "on a CPU install Mesa's OSMesa (Debian: apt-get install libosmesa6) and set MUJOCO_GL=osmesa; "
    "on a GPU set MUJOCO_GL=egl"
)


def has_display(environ: Mapping[str, str]) -> bool:
    """Whether an X11 or Wayland display is named in `environ`."""
    return bool(environ.get("DISPLAY") or environ.get("WAYLAND_DISPLAY"))


def has_gpu() -> bool:
    """Whether a GPU's device node is present (NVIDIA, or a DRM render node)."""
    return bool(glob.glob("/dev/nvidia[0-9]*") or glob.glob("/dev/dri/renderD*"))


def gl_backend(environ: Mapping[str, str], gpu: bool) -> str | None:
    """The `MUJOCO_GL` to use: the user's if set (or PyOpenGL's platform), None (MuJoCo's glfw
    default) with a display, else `egl` on a GPU and `osmesa` on the CPU."""
    if environ.get("MUJOCO_GL"):
        return environ["MUJOCO_GL"]
    if environ.get("PYOPENGL_PLATFORM", "").lower() in ("egl", "osmesa"):
        return environ["PYOPENGL_PLATFORM"].lower()
    if has_display(environ):
        return None
    return "egl" if gpu else "osmesa"


def choose_gl() -> None:
    """Set `MUJOCO_GL` in this process's environment where the user left it unset."""
    backend = gl_backend(os.environ, has_gpu())
    if backend is not None:
        os.environ.setdefault("MUJOCO_GL", backend)


def skip_gl() -> None:
    """For a command that draws nothing: where the user left `MUJOCO_GL` unset and MuJoCo is not
    imported yet, `disable`, so that importing it loads no OpenGL library."""
    if USER_GL is None and "mujoco" not in sys.modules:
        os.environ["MUJOCO_GL"] = "disable"


def check_gl() -> None:
    """Import MuJoCo, which refuses a `MUJOCO_GL` it does not know (a RuntimeError on import, so
    every command would fail): a one-line ConfigError instead."""
    try:
        import mujoco  # noqa: F401
    except RuntimeError as e:
        if "MUJOCO_GL" not in str(e):
            raise
        got = os.environ.get("MUJOCO_GL", "")
        raise ConfigError(
            "MUJOCO_GL", None, f"expected glfw, egl or osmesa, or unset (got {got!r})"
        ) from None


def glfw_reason(caught: Sequence[warnings.WarningMessage]) -> str | None:
    """GLFW's own reason for failing, from the warnings it gave before MuJoCo failed, if any."""
    return next((str(w.message) for w in caught if w.category.__name__ == "GLFWError"), None)
