"""The live tracker_node: real process, real topics, a source that goes away and comes back."""

import json
import re
import subprocess

import numpy as np
import pytest
import yaml
from filament_lab_bags import cdr
from render_arena import render
from ros_graph import Graph, executable
from support import assert_one_line_error

pytest.importorskip("rclpy")


def test_node_publishes_and_survives_a_lost_source(tmp_path):
    """A video file standing in for a camera (source_kind:=live): lost and reopened."""
    from geometry_msgs.msg import PoseArray
    from rclpy.qos import DurabilityPolicy, QoSProfile, qos_profile_sensor_data
    from sensor_msgs.msg import Image
    from std_msgs.msg import String

    truth = render(tmp_path / "camera.avi", n_frames=40)
    (tmp_path / "robot.yaml").write_text(yaml.safe_dump(truth.config))
    got = {"tracers": [], "chain": [], "arena": [], "image": []}
    with Graph(tmp_path) as graph:
        listener = graph.listener()
        listener.create_subscription(PoseArray, "/tracers", lambda m: got["tracers"].append(m),
                                     qos_profile_sensor_data, raw=True)
        listener.create_subscription(PoseArray, "/chain", lambda m: got["chain"].append(m),
                                     qos_profile_sensor_data, raw=True)
        listener.create_subscription(
            String, "/arena", lambda m: got["arena"].append(m.data),
            QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        listener.create_subscription(Image, "/tracker/image", lambda m: got["image"].append(m),
                                     qos_profile_sensor_data)
        graph.start("tracker", "tracker_node", config=tmp_path / "robot.yaml",
                    source=tmp_path / "camera.avi", reconnect_max_s=0.5, source_kind="live")
        assert graph.spin_until(lambda: len(got["chain"]) >= 25 and got["image"]
                                and got["arena"], 30), {k: len(v) for k, v in got.items()}
        arena = json.loads(got["arena"][0])
        assert arena["system"] == "robot" and arena["n_tracers"] == len(truth.tracers_px)
        assert arena["fps"] == 20.0  # the video's own rate, not the fps parameter's 30
        # /tracker/image: the camera frame with a red ring on each tracer found and the
        # midline in green.
        image = got["image"][-1]
        assert (image.height, image.width, image.encoding) == (800, 800, "bgr8")
        pixels = np.frombuffer(bytes(image.data), np.uint8).reshape(800, 800, 3)
        red = np.argwhere((pixels == [0, 0, 255]).all(axis=2))[:, ::-1]
        near = np.hypot(*(truth.tracers_px[:, None] - red[None]).transpose(2, 0, 1)).min(axis=1)
        assert (near < 6).all()  # a ring of radius 4 px around every true tracer
        assert (pixels == [0, 255, 0]).all(axis=2).sum() > 100
        counts = {len(cdr.pose_array_xy(m)[2]) for m in got["tracers"][-10:]}
        assert counts == {len(truth.tracers_px)}
        chains = [cdr.pose_array_xy(m)[2] for m in got["chain"]]
        assert {len(c) for c in chains} == {8}
        # Head first: between consecutive frames (not across the jump when the file restarts)
        # the chain moves towards its first bead.
        signs = []
        for before, after in zip(chains, chains[1:]):
            motion = after.mean(axis=0) - before.mean(axis=0)
            if 0 < np.hypot(*motion) < 0.02:
                signs.append(np.dot(after[0] - after[-1], motion) > 0)
        # The first frames are held until the head is known, so every frame is head first.
        assert len(signs) >= 10 and all(signs), signs
        # The camera goes away: the node keeps running and retries (every 0.5 s, so about
        # seven times in 4 s), then comes back. The loss and the recovery are logged once each.
        # The file's own end is a loss too ("no frame", then a reopen 0.5 s later): if it fell
        # just before the rename, that open loss is the one the rename prolongs.
        log = graph.log("tracker")
        open_loss = log.rfind("lost (") > log.rfind("reconnected")
        mark = log.rfind("\n", 0, log.rfind("lost (")) + 1 if open_loss else len(log)
        (tmp_path / "camera.avi").rename(tmp_path / "away.avi")
        graph.spin(4.0)
        assert graph.procs["tracker"].poll() is None
        before = len(got["tracers"])
        (tmp_path / "away.avi").rename(tmp_path / "camera.avi")
        assert graph.spin_until(lambda: len(got["tracers"]) > before + 5, 20)
        away = graph.log("tracker")[mark:]
        # (The file's end may also fall between reading the log and the rename: one more pair.)
        events = re.findall(r"lost \(|reconnected", away)
        assert events in (["lost (", "reconnected"], ["lost (", "reconnected"] * 2), away
        code = graph.stop("tracker")
    text = graph.log("tracker")
    assert "arena found" in text and "reconnecting" in text and "reconnected" in text, text
    assert code == 0 and "Traceback" not in text, text


def test_a_source_missing_at_start_is_waited_for_and_sets_its_own_rate(tmp_path):
    """The camera file appears a second after the node says it is missing: the node polls for
    it (at the fps parameter's rate, the only one it knows), then tracks at the video's own 20
    frames/s, which /arena reports. (It waited a fixed 2 s once, and a loaded machine started
    the node's first poll after the file was there.)"""
    from rclpy.qos import DurabilityPolicy, QoSProfile
    from std_msgs.msg import String

    truth = render(tmp_path / "later.avi", n_frames=30)
    (tmp_path / "robot.yaml").write_text(yaml.safe_dump(truth.config))
    arenas: list[str] = []
    with Graph(tmp_path) as graph:
        graph.listener().create_subscription(
            String, "/arena", lambda m: arenas.append(m.data),
            QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        graph.start("tracker", "tracker_node", config=tmp_path / "robot.yaml",
                    source=tmp_path / "camera.avi", fps=5.0, reconnect_max_s=0.5,
                    source_kind="live")
        assert graph.spin_until(lambda: "lost (cannot open)" in graph.log("tracker"), 30), \
            graph.log("tracker")
        graph.spin(1.0)  # a few polls of the missing file
        assert graph.procs["tracker"].poll() is None, graph.log("tracker")
        (tmp_path / "later.avi").rename(tmp_path / "camera.avi")
        assert graph.spin_until(lambda: arenas, 30), graph.log("tracker")
        code = graph.stop("tracker")
    assert json.loads(arenas[0])["fps"] == 20.0
    log = graph.log("tracker")
    assert log.count("lost (cannot open)") == 1 and "reconnected" in log, log
    assert code == 0 and "Traceback" not in log, log


#: A camera that does not say its frame rate (CAP_PROP_FPS 0, as V4L2 devices may): OpenCV's
#: FFmpeg backend says 25 for every file without one, so the node is started with
#: VideoCapture's answer replaced.
NO_RATE = """
import sys

import cv2


class NoRate:
    def __init__(self, *args):
        self.capture = OpenCV(*args)

    def get(self, prop):
        return 0.0 if prop == cv2.CAP_PROP_FPS else self.capture.get(prop)

    def __getattr__(self, name):
        return getattr(self.capture, name)


OpenCV, cv2.VideoCapture = cv2.VideoCapture, NoRate
from filament_lab_tracker.node import main

sys.exit(main())
"""


def test_a_source_without_a_rate_is_tracked_at_the_fps_parameter(tmp_path):
    """A 20 frames/s video whose rate the capture does not say, at fps:=12.5: /arena says
    12.5 and the node ticks every 80 ms."""
    import sys

    from geometry_msgs.msg import PoseArray
    from rclpy.qos import DurabilityPolicy, QoSProfile, qos_profile_sensor_data
    from std_msgs.msg import String

    truth = render(tmp_path / "camera.avi", n_frames=20)
    (tmp_path / "robot.yaml").write_text(yaml.safe_dump(truth.config))
    got: dict[str, list] = {"arena": [], "stamps": []}
    with Graph(tmp_path) as graph:
        listener = graph.listener()
        listener.create_subscription(
            String, "/arena", lambda m: got["arena"].append(m.data),
            QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        listener.create_subscription(
            PoseArray, "/chain",
            lambda m: got["stamps"].append(m.header.stamp.sec + m.header.stamp.nanosec * 1e-9),
            qos_profile_sensor_data)
        graph.start_command("tracker", [sys.executable, "-c", NO_RATE, "--ros-args",
                                        "-p", f"config:={tmp_path / 'robot.yaml'}",
                                        "-p", f"source:={tmp_path / 'camera.avi'}",
                                        "-p", "fps:=12.5", "-p", "source_kind:=live"])
        assert graph.spin_until(lambda: got["arena"] and len(got["stamps"]) >= 8, 30), \
            graph.log("tracker")
        code = graph.stop("tracker")
    assert json.loads(got["arena"][0])["fps"] == 12.5
    # Stamped at each tick of a 80 ms timer: a loaded machine only lengthens the steps, the
    # 30 frames/s default would shorten them to 33 ms.
    steps = np.diff(got["stamps"])
    assert np.median(steps) > 0.07, steps
    assert code == 0 and "Traceback" not in graph.log("tracker"), graph.log("tracker")


def test_annotate_false_publishes_no_image_and_notes_are_logged_once(tmp_path):
    """No /tracker/image with annotate off. The configuration is off in two ways (tracers
    said twice their size, the filament almost four times its length): each note is logged once,
    not on each of the frames that show it."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, qos_profile_sensor_data
    from sensor_msgs.msg import Image
    from std_msgs.msg import String

    truth = render(tmp_path / "camera.avi", n_frames=20)
    config = {**truth.config, "tracer_diameter_m": 2 * truth.config["tracer_diameter_m"],
              "contour_length_m": 1.2}  # eight 45 mm bots: about 0.32 m
    (tmp_path / "robot.yaml").write_text(yaml.safe_dump(config))
    got = {"image": 0, "arena": 0}
    with Graph(tmp_path) as graph:
        listener = graph.listener()
        listener.create_subscription(Image, "/tracker/image",
                                     lambda _m: got.__setitem__("image", got["image"] + 1),
                                     qos_profile_sensor_data)
        listener.create_subscription(
            String, "/arena", lambda _m: got.__setitem__("arena", 1),
            QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        graph.start("tracker", "tracker_node", config=tmp_path / "robot.yaml",
                    source=tmp_path / "camera.avi", annotate=False, source_kind="live")
        assert graph.spin_until(lambda: got["arena"], 30)
        graph.spin(2.0)  # the file's 20 frames and more: as a camera it is read again
        assert graph.stop("tracker") == 0
    assert got["image"] == 0
    log = graph.log("tracker")
    assert log.count("a single tracer covers") == 1, log
    assert log.count("not the configured contour_length_m") == 1, log


def test_missing_config_is_one_line(tmp_path):
    with Graph(tmp_path) as graph:
        proc = subprocess.run([executable("tracker_node")], env=graph.env,
                              capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "config" in proc.stderr and "Traceback" not in proc.stderr


@pytest.mark.parametrize(("parameter", "words"), [
    ("reconnect_max_s:=-1.0", "parameter reconnect_max_s must be positive, got -1.0"),
    ("reconnect_max_s:=.nan", "parameter reconnect_max_s must be a finite number, got nan"),
    ("fps:=-5.0", "parameter fps must be positive, got -5.0"),
])
def test_bad_parameters_are_one_line_before_the_camera_opens(tmp_path, parameter, words):
    """A negative or NaN back-off and a negative frame rate (the fallback for a source that
    does not give one) are refused at start, whatever the source."""
    truth = render(tmp_path / "v.avi", n_frames=2)
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(truth.config))
    with Graph(tmp_path) as graph:
        proc = subprocess.run([executable("tracker_node"), "--ros-args", "-p",
                               f"config:={tmp_path / 'c.yaml'}", "-p",
                               f"source:={tmp_path / 'v.avi'}", "-p", parameter],
                              env=graph.env, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip().splitlines()[-1].endswith(words), proc.stderr
    assert "Traceback" not in proc.stderr


def test_live_and_offline_arena_of_the_same_video_are_equal(tmp_path):
    """tracker_node and `filament-lab track` build /arena with one function from the same
    frames (those held until the head is known): the same JSON for the same video."""
    from rclpy.qos import DurabilityPolicy, QoSProfile
    from std_msgs.msg import String
    from support import read_with_rosbags, run_cli

    truth = render(tmp_path / "camera.avi", n_frames=40)
    config = tmp_path / "robot.yaml"
    config.write_text(yaml.safe_dump(truth.config))
    video = str(tmp_path / "camera.avi")
    proc = run_cli("track", video, "--config", config, "--out", tmp_path / "bag", "--quiet")
    assert proc.returncode == 0, proc.stderr
    offline = json.loads(read_with_rosbags(tmp_path / "bag")[2]["/arena"][0].data)
    live: list[str] = []
    with Graph(tmp_path) as graph:
        graph.listener().create_subscription(
            String, "/arena", lambda m: live.append(m.data),
            QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        graph.start("tracker", "tracker_node", config=config, source=video, source_kind="live")
        assert graph.spin_until(lambda: live, 30), graph.log("tracker")
        assert graph.stop("tracker") == 0
    assert json.loads(live[0]) == offline
    # Measured, not assumed: the median polyline length of the held frames, not (N − 1)·b.
    assert offline["contour_length_m"] != pytest.approx(
        (truth.config["n_beads"] - 1) * truth.config["bead_diameter_m"], rel=1e-3)


def test_a_video_file_is_played_once_and_a_missing_one_is_refused(tmp_path):
    """A 120-frame video: each frame is published at most once, then the node ends by itself
    (exit 0), saying how many frames it tracked; it used to start the file again, and its bag
    read as one long run. A file name that does not exist is one line and exit status 2 at
    start (it used to retry for ever)."""
    from geometry_msgs.msg import PoseArray
    from rclpy.qos import qos_profile_sensor_data

    truth = render(tmp_path / "run1.avi", n_frames=120)  # 6 s: discovery takes seconds on CI
    (tmp_path / "robot.yaml").write_text(yaml.safe_dump(truth.config))
    chains: list[object] = []
    with Graph(tmp_path) as graph:
        graph.listener().create_subscription(PoseArray, "/chain", chains.append,
                                             qos_profile_sensor_data, raw=True)
        graph.start("tracker", "tracker_node", config=tmp_path / "robot.yaml",
                    source=tmp_path / "run1.avi")
        assert graph.wait("tracker", timeout=60) == 0, graph.log("tracker")
        graph.spin(1.0)
        log = graph.log("tracker")
        missing = subprocess.run(
            [executable("tracker_node"), "--ros-args", "-p",
             f"config:={tmp_path / 'robot.yaml'}", "-p", f"source:={tmp_path / 'run2.avi'}"],
            env=graph.env, capture_output=True, text=True, timeout=60)
    assert "ended after 120 frame(s) tracked: done" in log and "reconnect" not in log, log
    stamps = [cdr.pose_array_xy(m)[0] for m in chains]
    # (discovery may miss the first frames on a loaded machine; none comes twice or past 120)
    assert 1 <= len(stamps) == len(set(stamps)) <= 120, len(stamps)
    assert_one_line_error(missing, "run2.avi' cannot be opened (no such file")
