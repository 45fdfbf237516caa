"""The domain ids a process draws: its own pool, its own id, fresh ones that never repeat early."""
import pytest

from epuck_common import ros_env


def test_the_pool_comes_from_epuck_domains(monkeypatch):
    monkeypatch.setenv("EPUCK_DOMAINS", "150-174")
    pool = ros_env.domain_pool()
    assert pool == range(150, 175)
    assert int(ros_env.private_domain()) in pool
    fresh = [ros_env.fresh_domain() for _ in range(len(pool) - 1)]
    assert len(set(fresh)) == len(pool) - 1 and ros_env.private_domain() not in fresh
    assert all(int(d) in pool for d in fresh)


def test_without_epuck_domains_the_pool_is_100_to_199(monkeypatch):
    monkeypatch.delenv("EPUCK_DOMAINS", raising=False)
    assert ros_env.domain_pool() == range(100, 200)


@pytest.mark.parametrize("spec", ["100", "a-b", "0-10", "150-120", "200-300"])
def test_a_bad_pool_is_named(monkeypatch, spec):
    monkeypatch.setenv("EPUCK_DOMAINS", spec)
    with pytest.raises(ValueError, match="EPUCK_DOMAINS"):
        ros_env.domain_pool()
