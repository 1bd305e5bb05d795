import numpy as np
import pytest
from filament_lab_analysis.clusters import Clusters
from support import scipy_cluster_labels


def test_exact_small_case():
    d = 1.0
    xy = np.array([[0, 0], [1.1, 0], [2.2, 0],      # a chain of three, 1.1 d apart: linked
                   [10, 0], [11.3, 0],              # 1.3 d apart: not linked (rule 1.2 d)
                   [20, 20]], dtype=float)
    c = Clusters(d).compute(xy)
    assert c.labels.tolist() == [0, 0, 0, 1, 2, 3]
    assert c.sizes.tolist() == [3, 1, 1, 1]
    assert c.n_clusters == 4 and c.mean_size == 6 / 4
    assert c.size_counts().tolist() == [0, 3, 0, 1]
    assert eval(repr(c), {"Clusters": Clusters}).link_distance_m == pytest.approx(1.2)


def test_empty_and_single():
    fresh = Clusters(1.0)
    assert fresh.n_clusters == 0 and fresh.labels.shape == (0,) and fresh.sizes.shape == (0,)
    empty = Clusters(1.0).compute(np.zeros((0, 2)))
    assert empty.n_clusters == 0 and np.isnan(empty.mean_size)
    assert empty.size_counts().tolist() == [0] and empty.size_counts(3).tolist() == [0, 0, 0, 0]
    one = Clusters(1.0).compute(np.array([[3.0, 4.0]]))
    assert one.sizes.tolist() == [1] and one.mean_size == 1.0


def test_linked_only_strictly_below_the_link_distance():
    """The design: linked when the centre distance is *below* link_factor × d_p."""
    c = Clusters(1.0, link_factor=1.25)
    assert c.compute(np.array([[0.0, 0.0], [1.25, 0.0]])).n_clusters == 2
    assert c.compute(np.array([[0.0, 0.0], [1.2499, 0.0]])).n_clusters == 1
    assert c.compute(np.array([[0.0, 0.0], [0.0, 1.25]])).n_clusters == 2


def test_size_counts_up_to_a_given_size():
    c = Clusters(1.0).compute(np.array([[0, 0], [1, 0], [2, 0], [9, 9], [20, 0], [21, 0.0]]))
    assert c.size_counts().tolist() == [0, 1, 1, 1]
    assert c.size_counts(5).tolist() == [0, 1, 1, 1, 0, 0]
    assert c.size_counts(2).tolist() == [0, 1, 1]


@pytest.mark.parametrize("kwargs", [dict(tracer_diameter_m=0.0), dict(tracer_diameter_m=-1.0),
                                    dict(tracer_diameter_m=1.0, link_factor=0.0),
                                    dict(tracer_diameter_m=-1.0, link_factor=1.2)])
def test_sizes_must_be_positive(kwargs):
    with pytest.raises(ValueError, match="^tracer_diameter_m and link_factor must be positive$"):
        Clusters(**kwargs)
    assert Clusters(1.0, link_factor=0.5).link_distance_m == 0.5


STRIPS = {  # (x range, y range): elongated and offset, so that a cell grid built from the wrong
    # axis or origin misses pairs
    "square": ((-12, 12), (-12, 12)), "wide": ((-25, 25), (-12, 12)),
    "x strip far up": ((-20, 0), (100, 101.5)), "y strip far right": ((100, 101.5), (-20, 0)),
    "x strip far down": ((0, 30), (-101.5, -100)), "tiny": ((-1, 1), (-1, 1)),
}


@pytest.mark.parametrize("n", [50, 600, 2000])
@pytest.mark.parametrize("where", STRIPS)
def test_agrees_with_scipy(n, where):
    (x0, x1), (y0, y1) = STRIPS[where]
    rng = np.random.default_rng(n)
    xy = np.column_stack([rng.uniform(x0, x1, n), rng.uniform(y0, y1, n)])
    c = Clusters(0.5).compute(xy)
    k, labels = scipy_cluster_labels(xy, 0.6)
    assert c.n_clusters == k
    # Same partition: a bijection between label sets.
    assert len(set(zip(c.labels.tolist(), labels.tolist()))) == k


@pytest.mark.parametrize("scale", [1e-3, 1.0, 2.0, 40.0])
@pytest.mark.parametrize("where", ["square", "x strip far up", "tiny"])
def test_the_partition_does_not_depend_on_the_unit(scale, where):
    """The same configuration in metres, σ or larger units (a link distance below, at and far
    above 1): the partition is scipy's in every unit. Cell arithmetic that is right only for
    link distances below one unit (a cell index multiplied by the cell size instead of
    divided) passed every other test."""
    (x0, x1), (y0, y1) = STRIPS[where]
    rng = np.random.default_rng(3)
    xy = np.column_stack([rng.uniform(x0, x1, 600), rng.uniform(y0, y1, 600)]) * scale
    c = Clusters(0.5 * scale).compute(xy)
    k, labels = scipy_cluster_labels(xy, 0.6 * scale)
    assert c.n_clusters == k
    assert len(set(zip(c.labels.tolist(), labels.tolist()))) == k
