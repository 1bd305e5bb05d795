import numpy as np
import pytest
from analysis.clusters import Clusters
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
    assert Clusters(1.0).compute(np.zeros((0, 2))).n_clusters == 0
    one = Clusters(1.0).compute(np.array([[3.0, 4.0]]))
    assert one.sizes.tolist() == [1] and one.mean_size == 1.0


@pytest.mark.parametrize("n, box", [(600, 12.0), (600, 25.0), (2000, 20.0), (50, 1.0)])
def test_agrees_with_scipy(n, box):
    rng = np.random.default_rng(n + int(box))
    xy = rng.uniform(-box, box, (n, 2))
    c = Clusters(0.5).compute(xy)
    k, labels = scipy_cluster_labels(xy, 0.6)
    assert c.n_clusters == k
    # Same partition: a bijection between label sets.
    assert len(set(zip(c.labels.tolist(), labels.tolist()))) == k
