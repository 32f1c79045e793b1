"""What the Gymnasium and PettingZoo environments share to show an episode."""

from __future__ import annotations

import os

from gymnasium import logger


class Rendered:
    """``render()`` and ``to_html(path)`` of an environment whose ``_native`` Rust
    environment records its trajectory under ``render_mode="rgb_array"``."""

    render_mode: str | None
    _native: object

    def render(self):
        """With ``render_mode="rgb_array"``, the trajectories so far as an RGB
        array ``(height, width, 3)``."""
        if self.render_mode is None:
            logger.warn("render() was called without a render_mode; make the env with render_mode='rgb_array'")
            return None
        return self._native.render()

    def to_html(self, path):
        """Writes the episode so far as one self-contained HTML page to ``path``: the
        playback of ``skfacl view`` (play/pause, a time slider, every agent's path and
        heading, the pursuers' Apollonius circles, the values at each instant), drawn
        by the same Rust code. Needs ``render_mode="rgb_array"``, which records the
        trajectory."""
        if self.render_mode is None:
            raise RuntimeError("to_html: make the env with render_mode='rgb_array' (it records the trajectory)")
        self._native.to_html(os.fspath(path))
