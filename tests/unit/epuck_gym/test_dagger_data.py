"""DAgger's data set: rows stay whole (ir, cam and label together) when sampled."""
import numpy as np

from epuck_gym.dagger import FIELDS, Data


def _data(n):
    k = np.arange(n, dtype=float)[:, None]
    return Data(*(k + np.zeros((n, w)) + 0.1 * j for j, w in enumerate(FIELDS.values())))


def test_capping_keeps_at_most_n_whole_rows():
    capped = _data(100).capped(30, np.random.default_rng(1))
    assert len(capped) == 30 and np.allclose(capped.ir[:, 0], capped.cam[:, 0] - 0.1)
    assert len(_data(10).capped(30, np.random.default_rng(1))) == 10
