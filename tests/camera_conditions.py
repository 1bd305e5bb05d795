"""The camera conditions of tests/tracker_node/test_cameras.py and how a tracked bag is scored
against the second renderer's truth (tests/render_camera.py)."""

from __future__ import annotations

import numpy as np
from render_camera import GRAIN_BGR, Scene, cluster_labels, variant
from scipy.spatial import cKDTree

N_FRAMES = 20
BASE = Scene(oversample=2)
WORM = variant(BASE, system="worm", arena_diameter_m=0.035, tracer_diameter_m=0.0007,
               bead_diameter_m=0.0008, n_beads=30, tracer_shape="disc", n_tracers=200,
               tracer_bgr=GRAIN_BGR)

#: name: (scene, least recall, largest error / d, least clear fraction, least exact fraction)
CONDITIONS: dict[str, tuple[Scene, float, float, float, float]] = {
    "squares at random rotations": (BASE, 0.98, 0.05, 0.95, 0.95),
    "squares aligned": (variant(BASE, rotate=False), 0.98, 0.05, 0.95, 0.95),
    "discs": (variant(BASE, tracer_shape="disc"), 0.98, 0.05, 0.95, 0.95),
    "tracers 20 % smaller": (variant(BASE, size_factor=0.8), 0.98, 0.05, 0.95, 0.95),
    "tracers 20 % larger": (variant(BASE, size_factor=1.2), 0.98, 0.05, 0.95, 0.95),
    "600 tracers": (variant(BASE, n_tracers=600, tracer_diameter_m=0.015), 0.98, 0.05, 0.95,
                    0.95),
    "partly hidden under the filament": (variant(BASE, hide=0.3), 0.98, 0.05, 0.95, 0.5),
    "uneven light and a shadow": (variant(BASE, light=0.5, shadow=True), 0.98, 0.05, 0.95,
                                  0.95),
    "motion blur": (variant(BASE, blur_subframes=5, speed_beads_per_frame=0.6), 0.98, 0.05,
                    0.95, 0.8),
    "tracers close to the floor's colour": (variant(BASE, tracer_bgr=(150, 175, 190)), 0.98,
                                            0.06, 0.95, 0.95),
    "worm dish (35 mm, 0.7 mm grains)": (WORM, 0.98, 0.05, 0.95, 0.95),
}


def _clusters_found(truth_m, found_m, link_m, d_m, which):
    """Whether each true cluster in ``which`` (labels) has exactly one tracked cluster of its
    size among the tracked tracers within 0.6 d of its members."""
    true_labels = cluster_labels(truth_m, link_m)
    found_labels = cluster_labels(found_m, link_m)
    tree = cKDTree(found_m) if len(found_m) else None
    for label in which:
        members = truth_m[true_labels == label]
        near = ([] if tree is None else
                sorted({int(i) for p in members for i in tree.query_ball_point(p, 0.6 * d_m)}))
        tracked = set(found_labels[near].tolist())
        if len(tracked) != 1 or (found_labels == tracked.pop()).sum() != len(members):
            return False
    return True


def measure(truth, frames) -> dict[str, float]:
    """The condition's figures (module docstring) from the tracked bag's frames."""
    scene = truth.scene
    d = scene.tracer_diameter_m * scene.size_factor
    recall, error, clear, exact, count = [], [], [], [], []
    for frame in frames:
        k = int(round(frame.stamp_ns * scene.fps / 1e9))
        true = truth.tracers_m[k]
        visible = truth.hidden[k] < 0.5
        if len(frame.tracers):
            dist = cKDTree(frame.tracers).query(true)[0]
        else:
            dist = np.full(len(true), np.inf)
        hit = visible & (dist < d / 2)
        recall.append(hit.sum() / visible.sum())
        error.append(dist[hit].mean() / d)
        labels = cluster_labels(true, truth.link_m)
        body = cKDTree(truth.body_m[k])
        gap = body.query(true)[0] - scene.bead_diameter_m / 2 - truth.diameters_m / 2
        near_body = set(labels[gap < d].tolist())
        every = sorted(set(labels.tolist()))
        clear.append(_clusters_found(true, frame.tracers, truth.link_m, d,
                                     [c for c in every if c not in near_body]))
        exact.append(_clusters_found(true, frame.tracers, truth.link_m, d, every)
                     and len(frame.tracers) == len(true))
        count.append(len(frame.tracers) - len(true))
    return {"frames": len(frames), "recall": float(np.min(recall)),
            "error_d": float(np.mean(error)), "clear": float(np.mean(clear)),
            "exact": float(np.mean(exact)), "count_min": int(np.min(count)),
            "count_max": int(np.max(count))}
