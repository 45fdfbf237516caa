"""The quick tier (`make test-fast`): tests of plain logic, without ROS and without other
processes, so the whole tier runs in seconds.  Each test here runs with rclpy's contexts
and every new process refused: a test that needs either belongs in tests/ros or tests/system."""
from __future__ import annotations

import multiprocessing.process
import subprocess

import pytest


class NotInTheQuickTier(RuntimeError):
    pass


def _refuse(what: str):
    def refused(*args, **kwargs):
        raise NotInTheQuickTier(f"a unit test may not {what}: it belongs in tests/ros or tests/system")
    return refused


@pytest.fixture(autouse=True)
def no_ros_and_no_processes(monkeypatch):
    from rclpy.context import Context
    monkeypatch.setattr(Context, "init", _refuse("start rclpy"))
    monkeypatch.setattr(subprocess.Popen, "__init__", _refuse("start a process"))
    monkeypatch.setattr(multiprocessing.process.BaseProcess, "start", _refuse("start a process"))
