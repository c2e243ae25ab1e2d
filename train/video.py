"""Episode videos (MP4): ``python -m train evaluate ... --video DIR``.

One seeded episode is recorded through gymnasium's ``RecordVideo`` (which needs moviepy: the
project's optional ``video`` extra, ``pip install -c constraints.txt -e ".[video]"``). Two changes
to its defaults keep long episodes (4000-7000 control steps at 50 Hz) practical:

* a frame stride: only every ``stride``-th step is rendered and recorded, with
  ``stride = round(speedup * render_fps / fps)``; the default 25 fps at 2x real time renders every
  4th step (the 135 s paper-pulse-floor episode becomes a 68 s video of ~1700 frames, ~1.2 MB,
  recorded in ~10 s);
* frames are streamed to moviepy's ffmpeg writer as they come instead of being held in memory
  until the episode ends (``RecordVideo`` keeps every frame: 1 MB each at 600 x 600).

The last step of the episode is always in the video.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # type hints only: moviepy is an optional dependency
    from moviepy.video.io.ffmpeg_writer import FFMPEG_VideoWriter

#: video frame rate [1/s] and playback speed relative to simulated time [-]
DEFAULT_FPS = 25
DEFAULT_SPEEDUP = 2.0

INSTALL_HINT = ('recording videos needs moviepy, the optional "video" extra: '
                'pip install -c constraints.txt -e ".[video]"  (or: pip install moviepy)')


def frame_stride(render_fps: float, fps: float = DEFAULT_FPS,
                 speedup: float = DEFAULT_SPEEDUP) -> int:
    """Steps per video frame so that ``fps`` frames per second play ``speedup`` times real time
    (the env steps at ``render_fps``)."""
    if fps <= 0 or speedup <= 0:
        raise ValueError(f"fps={fps!r} and speedup={speedup!r} must be > 0")
    return max(1, int(round(speedup * render_fps / fps)))


def require_moviepy() -> type[FFMPEG_VideoWriter]:
    """moviepy's ffmpeg writer class; an ``ImportError`` with the install hint without moviepy."""
    try:
        import moviepy  # noqa: F401  (gymnasium's RecordVideo needs it too)
        from moviepy.video.io.ffmpeg_writer import FFMPEG_VideoWriter
    except ImportError as exc:
        raise ImportError(INSTALL_HINT) from exc
    return FFMPEG_VideoWriter


def _record_video_class():
    """``RecordVideo`` with a frame stride and streamed writing (built lazily: gymnasium's
    wrapper checks for moviepy when constructed)."""
    from gymnasium.wrappers import RecordVideo

    writer_cls = require_moviepy()

    class StridedRecordVideo(RecordVideo):
        """Records every ``stride``-th frame of the triggered episodes, streamed to the MP4."""

        def __init__(self, env, video_folder: str, *, stride: int = 1, **kwargs: Any) -> None:
            super().__init__(env, video_folder, **kwargs)
            if stride < 1:
                raise ValueError(f"stride={stride!r} must be >= 1")
            self.stride = int(stride)
            self._writer = None
            self._calls = 0  # capture requests in the current recording
            self.frames_written = 0
            self.last_captured = False  # the most recent step's frame is in the video
            self.video_paths: list[Path] = []

        def start_recording(self, video_name: str) -> None:
            super().start_recording(video_name)
            self._calls = 0
            self.frames_written = 0

        def _capture_frame(self, force: bool = False) -> None:
            assert self.recording, "Cannot capture a frame, recording wasn't started."
            k = self._calls
            self._calls += 1
            self.last_captured = force or k % self.stride == 0
            if not self.last_captured:
                return
            frame = self.env.render()
            if isinstance(frame, list):  # render_mode="rgb_array_list"
                frame = frame[-1] if frame else None
            if frame is None:
                return
            if self._writer is None:
                h, w = frame.shape[:2]
                path = os.path.join(self.video_folder, f"{self._video_name}.mp4")
                self._writer = writer_cls(path, (w, h), self.frames_per_sec, codec="libx264",
                                          ffmpeg_params=["-pix_fmt", "yuv420p"])
                self._writer_path = Path(path)
            self._writer.write_frame(frame)
            self.frames_written += 1

        def capture_last(self) -> None:
            """Add the current frame if the stride skipped it (call at the episode's end)."""
            if self.recording and not self.last_captured:
                self._capture_frame(force=True)

        def stop_recording(self) -> None:
            assert self.recording, "stop_recording was called, but no recording was started"
            if self._writer is not None:
                self._writer.close()
                self.video_paths.append(self._writer_path)
                self._writer = None
            self.recorded_frames = []
            self.recording = False
            self._video_name = None

    return StridedRecordVideo


def record_video(factory: Callable[[Any], Any], scenario: str, seed: int, out_dir: str | Path,
                 env_kwargs: Mapping[str, Any] | None = None, *, fps: int = DEFAULT_FPS,
                 speedup: float = DEFAULT_SPEEDUP) -> Path:
    """Record one seeded episode of ``scenario`` with the policy ``factory(env)`` as an MP4.

    Every ``frame_stride(render_fps, fps, speedup)``-th step is a frame (and the last one), played
    at ``fps``: ``speedup`` times real time. Returns ``out_dir/<scenario>_seed<seed>.mp4``.
    """
    from train.evaluate import make_env, rollout

    require_moviepy()
    kwargs = dict(env_kwargs or {})
    kwargs.pop("render_mode", None)
    env = make_env(scenario, render_mode="rgb_array", **kwargs)
    out = Path(out_dir)
    stride = frame_stride(env.metadata.get("render_fps", 50), fps, speedup)
    name = f"{scenario}_seed{seed}"
    with warnings.catch_warnings():  # the folder may hold other videos: names are distinct
        warnings.filterwarnings("ignore", message=".*Overwriting existing videos")
        rec = _record_video_class()(env, str(out), stride=stride,
                                    episode_trigger=lambda ep: ep == 0, name_prefix=name,
                                    fps=fps, disable_logger=True)
    try:
        policy = factory(env)
        rollout(rec, policy, seed)
        rec.capture_last()
    finally:
        rec.close()
    if not rec.video_paths:
        raise RuntimeError(f"no video was written for {scenario} (seed {seed})")
    final = out / f"{name}.mp4"
    os.replace(rec.video_paths[-1], final)
    return final


__all__ = ["DEFAULT_FPS", "DEFAULT_SPEEDUP", "frame_stride", "record_video"]
