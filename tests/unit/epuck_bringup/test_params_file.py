"""Parameter files under a namespace: a bare node name as a key becomes `/**/name`, so that
it still reaches the node; other keys and the values stay as they were."""
import yaml

from epuck_bringup.params_file import in_any_namespace


def test_bare_node_names_reach_the_node_in_any_namespace(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("seek_node:\n  ros__parameters:\n    target_color: red\n"
                 "/robot1/avoid_node:\n  ros__parameters:\n    threshold: 300\n"
                 "/**:\n  ros__parameters:\n    use_sim_time: true\n")
    out = tmp_path / "out"
    out.mkdir()
    moved = yaml.safe_load(open(in_any_namespace(str(f), out)))
    assert moved == {"/**/seek_node": {"ros__parameters": {"target_color": "red"}},
                     "/robot1/avoid_node": {"ros__parameters": {"threshold": 300}},
                     "/**": {"ros__parameters": {"use_sim_time": True}}}


def test_a_file_of_full_names_is_passed_as_it_is(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("/robot1/seek_node:\n  ros__parameters:\n    target_color: red\n")
    assert in_any_namespace(str(f), tmp_path / "unused") == str(f.resolve())
