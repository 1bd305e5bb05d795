"""PoseArray encoding and decoding for 600 poses: filament_lab_bags.cdr's numpy codec (what every
publisher
and reader here uses) against rosbags' typestore serialiser and deserialiser, in the same run.
Prints the time per message and the ratio.
"""

from __future__ import annotations

import numpy as np
from common import best_time
from filament_lab_bags import cdr


def main() -> int:
    xy = np.random.default_rng(0).uniform(-1, 1, (600, 2))
    stamp = 1_234_567_890_123
    ours = cdr.serialize_pose_array(stamp, xy)
    assert ours == cdr.serialize_pose_array_rosbags(stamp, xy)
    n = 200
    enc = best_time(lambda: [cdr.serialize_pose_array(stamp, xy) for _ in range(n)]) / n
    enc_rb = best_time(lambda: [cdr.serialize_pose_array_rosbags(stamp, xy)
                                for _ in range(20)]) / 20
    dec = best_time(lambda: [cdr.pose_array_xy(ours) for _ in range(n)]) / n
    dec_rb = best_time(lambda: [cdr._pose_array_xy_rosbags(ours) for _ in range(20)]) / 20
    print(f"PoseArray of 600 poses: encode {1e6 * enc:.1f} µs vs rosbags {1e6 * enc_rb:.0f} µs "
          f"({enc_rb / enc:.0f}×); decode {1e6 * dec:.1f} µs vs rosbags {1e6 * dec_rb:.0f} µs "
          f"({dec_rb / dec:.0f}×)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
