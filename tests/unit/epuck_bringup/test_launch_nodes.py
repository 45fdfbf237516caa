"""What the launch files start (epuck_bringup/launch_nodes.py, no `launch` package needed):
one node per row of the system table with the run's parameters, the controller alone for
Webots' and the real e-puck, and every bad argument refused naming it."""
import pytest

from epuck_bringup.launch_nodes import ARGUMENTS, ROBOTS, nodes
from epuck_bringup.launcher import build_parser
from epuck_bringup.system import SYSTEM
from epuck_control.settings import SEEK_WEIGHT
from paths import package_dir
from safeio.errors import InputError


def by_name(described):
    return {n["name"]: n for n in described}


def test_the_simulation_launch_starts_every_row_of_the_system_table_as_the_launcher_does():
    described = nodes("epuck", {a.name: a.default for a in ARGUMENTS["epuck"]})
    assert [(n["package"], n["executable"], n["name"]) for n in described] == \
        [(s.package, s.package, s.name) for s in SYSTEM]
    n = by_name(described)
    sim = n["epuck_sim"]["parameters"][-1]
    assert "use_sim_time" not in sim and sim["real_time_factor"] == 1.0 and sim["lockstep"] is False
    assert n["arbiter_node"]["parameters"][-1] == {"cmd_vel_stamped": False, "reflex": True,
                                                   "seek_weight": SEEK_WEIGHT, "use_sim_time": True}
    assert n["avoid_node"]["parameters"][-1]["caution_memory"] == 1.0
    assert n["seek_node"]["parameters"][-1]["target_color"] == "green"        # the default world's target
    assert all(d["remappings"] == [] and d["namespace"] == "" for d in described)


def test_arguments_reach_the_nodes(tmp_path):
    params = tmp_path / "p.yaml"
    params.write_text("/**/arbiter_node:\n  ros__parameters:\n    bias: 0.02\n")
    world = package_dir("epuck_sim_node") / "worlds" / "walls_only.yml"
    n = by_name(nodes("epuck", {"world": str(world), "seed": "7", "rtf": "0", "lockstep": "true", "reflex": "false",
                                "seek_weight": "0.1", "namespace": "/robot1", "target_color": "red",
                                "params_file": str(params)}))
    sim = n["epuck_sim"]["parameters"][-1]
    assert (sim["world"], sim["seed"], sim["real_time_factor"], sim["lockstep"]) == (str(world), 7, 0.0, True)
    assert n["avoid_node"]["parameters"][-1]["caution_memory"] == 0.0      # no reflex: no caution memory
    assert n["arbiter_node"]["parameters"][-1]["seek_weight"] == 0.1
    assert n["seek_node"]["parameters"][-1]["target_color"] == "red"
    assert all(d["namespace"] == "/robot1" and d["parameters"][0] == str(params) for d in n.values())


@pytest.mark.parametrize("robot", ["webots", "real"])
def test_the_controller_launch_drives_another_robot_with_its_topics(robot):
    described = nodes("controller", {"robot": robot})
    assert [d["name"] for d in described] == [s.name for s in SYSTEM if s.name != "epuck_sim"]
    profile = ROBOTS[robot]
    n = by_name(described)
    for name in ("seek_node", "wander_node"):
        assert n[name]["remappings"] == [("camera/image_raw", profile.image)]
    assert all(d["parameters"][-1]["use_sim_time"] is profile.sim_time for d in described)
    assert n["arbiter_node"]["parameters"][-1]["cmd_vel_stamped"] is profile.cmd_vel_stamped
    assert by_name(nodes("controller", {"robot": robot, "use_sim_time": "true"}))["avoid_node"]["parameters"][-1][
        "use_sim_time"] is True


@pytest.mark.parametrize("launch, values, argument", [
    ("epuck", {"rtf": "fast"}, "rtf:=fast: must be a number"),
    ("epuck", {"rtf": "-1"}, "rtf:=-1: must be in 0..1000"),
    ("epuck", {"seed": "1.5"}, "seed:=1.5: must be an integer"),
    ("epuck", {"lockstep": "maybe"}, "lockstep:=maybe: must be true or false"),
    ("epuck", {"seek_weight": "nan"}, "seek_weight:=nan: must be in 0..10"),
    ("epuck", {"world": "/no/such/world.yml"}, "world:=/no/such/world.yml"),
    ("epuck", {"params_file": "/no/such.yaml"}, "params_file:=/no/such.yaml"),
    ("controller", {"robot": "khepera"}, "robot:=khepera: must be one of sim, webots, real"),
])
def test_a_bad_argument_is_refused_naming_it(launch, values, argument):
    with pytest.raises(InputError) as err:
        nodes(launch, values)
    assert str(err.value).startswith(argument)


def test_the_launch_arguments_mirror_the_launchers_options():
    options = {o for a in build_parser()._actions for o in a.option_strings}
    robot_only = {"robot", "use_sim_time"}
    for launch, args in ARGUMENTS.items():
        for a in args:
            if a.name not in robot_only:
                assert "--" + a.name.replace("_", "-") in options, (launch, a.name)


def test_the_learned_controller_is_the_layer_nodes_with_learned_networks_and_no_wander_node():
    n = by_name(nodes("epuck", {"controller": "learned"}))
    assert list(n) == ["epuck_sim", "avoid_node", "seek_node", "arbiter_node"]
    assert n["avoid_node"]["parameters"][-1]["layer"] == "learned"
    assert n["avoid_node"]["parameters"][-1]["caution_memory"] == 0.0
    assert n["seek_node"]["parameters"][-1]["layer"] == "learned"
    arbiter = n["arbiter_node"]["parameters"][-1]
    assert (arbiter["fusion"], arbiter["wander_layer"], arbiter["reflex"]) == ("learned", False, False)
    launcher = build_parser().parse_args(["--controller", "learned"])
    assert launcher.controller == "learned"
    with pytest.raises(InputError, match=r"controller:=handmade: must be one of full, learned"):
        nodes("epuck", {"controller": "handmade"})


def test_the_launcher_waits_for_the_topics_of_the_nodes_the_run_has():
    """Its starter waits until someone publishes each of these (per robot): a node the run
    does not start must not be waited for (the learned controller has no wander layer)."""
    from epuck_bringup.system import RunOptions, outputs_for
    from epuck_common import topics
    full = (topics.AVOID_SUGGESTION, topics.SEEK_SUGGESTION, topics.WANDER_SUGGESTION, topics.CMD_VEL)
    assert outputs_for(RunOptions()) == full
    assert outputs_for(RunOptions(controller="learned")) == (topics.AVOID_SUGGESTION, topics.SEEK_SUGGESTION,
                                                             topics.CMD_VEL)
    # every node of the controller says what it publishes, and the recorder waits for all of it
    assert {spec.output for spec in SYSTEM if spec.per_robot} == set(full) <= set(topics.PUBLISHED)
