"""Human mode on a machine without a display says that its window is not visible."""

import os

import gymnasium as gym
import pytest


@pytest.mark.skipif(bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")),
                    reason="a display is attached: SDL opens a real window")
def test_human_mode_without_a_display_warns(monkeypatch):
    monkeypatch.delenv("SDL_VIDEODRIVER", raising=False)  # let SDL choose (it falls back)
    import pygame

    env = gym.make("vortex_env:VortexPulse-v0", render_mode="human")
    try:
        with pytest.warns(RuntimeWarning, match="not visible"):
            env.reset(seed=0)
        assert pygame.display.get_driver() in ("offscreen", "dummy")
    finally:
        env.close()
        os.environ.pop("SDL_VIDEODRIVER", None)  # the fallback may have set it
