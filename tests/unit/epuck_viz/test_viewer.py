"""epuck_viz.viewer without a browser: the served files, the subprotocol patch, the layout,
the command line's refusals."""
from __future__ import annotations

import json
import urllib.error
import urllib.request

import pytest

from epuck_viz import viewer
from epuck_viz.foxglove_layout import studio_layout, topics_named
from safeio.errors import InputError


def fake_app(folder, bundle=b'const SUPPORTED_SUBPROTOCOL = "foxglove.websocket.v1";', versions=viewer.APP):
    """A folder laid out as `npm install` leaves it, with a one-line bundle."""
    for name, version in versions.items():
        (folder / "node_modules" / name).mkdir(parents=True)
        (folder / "node_modules" / name / "package.json").write_text(json.dumps({"version": version}))
    viewer.bundle(folder).parent.mkdir(parents=True)
    viewer.bundle(folder).write_bytes(bundle)
    (viewer.bundle(folder).parent / "1.chunk.js").write_text("chunk")
    (folder / "node_modules" / "react" / "umd").mkdir()
    (folder / "node_modules" / "react" / "umd" / "react.production.min.js").write_text("react")
    return folder


def get(url: str) -> bytes:
    with urllib.request.urlopen(url, timeout=10) as r:
        return r.read()


def test_the_server_serves_the_page_react_the_chunks_the_patched_bundle_and_the_layout(tmp_path):
    folder = fake_app(tmp_path)
    with viewer.ViewerServer(folder, port=0, namespace="/epuck2").started() as server:
        base = f"http://127.0.0.1:{server.server_address[1]}"
        assert b"studio/assets/index.js" in get(base + "/") and b"initI18n" in get(base + "/host.js")
        assert get(base + "/react/umd/react.production.min.js") == b"react"
        assert get(base + "/studio/assets/1.chunk.js") == b"chunk"
        assert get(base + "/studio/assets/index.js") == b'const SUPPORTED_SUBPROTOCOL = "foxglove.sdk.v1";'
        assert json.loads(get(base + "/layout.json")) == studio_layout("/epuck2")
        with pytest.raises(urllib.error.HTTPError):
            get(base + "/react/../../../../etc/passwd")
        assert "ds.url=ws%3A%2F%2F127.0.0.1%3A8765" in server.url("ws://127.0.0.1:8765")
    assert viewer.bundle(folder).read_bytes().count(b"websocket.v1") == 1      # the original kept


def test_a_bundle_that_offers_no_such_subprotocol_is_refused_naming_it(tmp_path):
    folder = fake_app(tmp_path, bundle=b"const SUPPORTED = 'something else';")
    with pytest.raises(InputError, match="offers no \"foxglove.websocket.v1\" subprotocol") as err:
        viewer.ViewerServer(folder, port=0)
    assert str(viewer.bundle(folder)) in str(err.value)


def test_other_versions_are_not_the_installed_app(tmp_path):
    assert not viewer.installed(fake_app(tmp_path, versions={**viewer.APP, "react": "18.2.0"}))
    assert viewer.installed(fake_app(tmp_path / "ok"))


def test_the_layout_shows_the_robots_topics_under_its_namespace():
    assert {"/scene", "/tf", "/camera/image_raw", "/ps0", "/ps7", "/cmd_vel"} <= topics_named(studio_layout())
    assert {"/epuck1/camera/image_raw", "/epuck1/ps3", "/epuck1/cmd_vel"} <= topics_named(studio_layout("/epuck1/"))


@pytest.mark.parametrize("argv, words", [
    (["--connect", "http://127.0.0.1:8765"], "--connect: not a WebSocket address"),
    (["--port", "70000"], "--port: a port is 0..65535"),
    (["--extent", "0"], "--extent: the arena's size is positive"),
    (["--screenshot", "shot.jpg"], "must end in .png"),
])
def test_bad_options_are_one_line_and_exit_2(capsys, argv, words):
    assert viewer.main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err


def test_an_app_not_installed_says_how_to_install_it(tmp_path, capsys):
    assert viewer.main(["--dir", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "python -m epuck_viz.viewer --install" in err
