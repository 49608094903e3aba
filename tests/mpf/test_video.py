"""mpf.video.Mp4Writer: the video has the frames' size."""
import imageio_ffmpeg
import numpy as np

from mpf.video import Mp4Writer


def test_a_small_camera_s_video_keeps_its_size(tmp_path):
    path = tmp_path / "v.mp4"
    writer = Mp4Writer(path, 15, (160, 90))  # 90 px: not a multiple of 8 or 16
    for level in range(0, 200, 20):
        writer.write(np.full((90, 160, 3), level, np.uint8))
    writer.close()
    frames = imageio_ffmpeg.read_frames(str(path))
    assert next(frames)["size"] == (160, 90)
    assert sum(1 for _ in frames) == 10
