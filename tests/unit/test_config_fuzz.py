"""Malformed configs, generated: every one gets exit code 2 and one line naming the key."""
import copy

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from granflow.cli import main
from granflow.config import read_yaml
from tests.conftest import CONFIGS

BASE = read_yaml(CONFIGS / "sheikh2015.yaml")
NOT_A_NUMBER = ["abc", [1.0], {"x": 1}, True, None]
NON_FINITE = [float("nan"), float("inf"), float("-inf")]
POSITIVE = ["run.duration", "cell.radius", "grains.radius", "grains.mass", "driver.frequency", "driver.rms_velocity",
            "output.interval", "contacts.grain_grain.stiffness", "contacts.grain_base.reference_velocity"]
NON_NEGATIVE = ["run.settle", "run.gravity", "grains.initial_speed"]
INTEGERS = ["grains.count", "run.seed"]
TYPES = ["driver.type", "integrator.type", "contacts.grain_wall.type", "diagnostics.0.type"]
SECTIONS = ["run", "cell", "grains", "contacts", "driver", "output", "contacts.grain_base"]
REQUIRED = ["run", "cell", "grains", "contacts", "driver", "run.duration", "run.seed", "cell.radius", "grains.count",
            "grains.radius", "grains.mass", "driver.frequency", "contacts.grain_grain", "contacts.grain_base.type"]


def mutations():
    number_paths = POSITIVE + NON_NEGATIVE + INTEGERS
    return st.one_of(
        st.tuples(st.just("set"), st.sampled_from(number_paths), st.sampled_from(NOT_A_NUMBER + NON_FINITE)),
        st.tuples(st.just("set"), st.sampled_from(POSITIVE), st.floats(max_value=0.0, allow_nan=False)),
        st.tuples(st.just("set"), st.sampled_from(NON_NEGATIVE), st.floats(max_value=-1e-12, allow_nan=False,
                                                                           allow_infinity=False)),
        st.tuples(st.just("set"), st.sampled_from(INTEGERS), st.floats(0.1, 1e6).filter(lambda x: not x.is_integer())),
        st.tuples(st.just("set"), st.sampled_from(TYPES), st.one_of(st.sampled_from(["hrtz", "", "sinus"]),
                                                                     st.integers(), st.none())),
        st.tuples(st.just("set"), st.sampled_from(SECTIONS), st.one_of(st.integers(), st.text(max_size=5),
                                                                        st.lists(st.integers(), max_size=2))),
        st.tuples(st.just("set"), st.just("contacts.grain_base.restitution"),
                  st.one_of(st.floats(min_value=1.0001, allow_nan=False), st.floats(max_value=0.0), st.just("high"))),
        st.tuples(st.just("unknown"), st.sampled_from(SECTIONS), st.text("abcdefgh_", min_size=3, max_size=8)),
        st.tuples(st.just("delete"), st.sampled_from(REQUIRED), st.none()),
        st.tuples(st.just("yaml"), st.sampled_from(["run: {duration: 1", "run:\n  - a\n b: c", "\t- x", "a: [1, 2"]),
                  st.none()),
    )


def apply(data, kind, path, value):
    parts = path.split(".") if kind != "yaml" else []
    node = data
    for part in parts[:-1]:
        node = node[int(part)] if isinstance(node, list) else node[part]
    last = parts[-1] if parts else None
    if kind == "set":
        node[last] = value
    elif kind == "unknown":
        node[last][value if value not in node[last] else value + "_x"] = 1
    elif kind == "delete":
        del node[last]
    return data


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(mutation=mutations())
def test_malformed_config_is_one_line_naming_the_key(tmp_path_factory, capsys, mutation):
    kind, path, value = mutation
    target = tmp_path_factory.mktemp("fuzz") / "c.yaml"
    if kind == "yaml":
        target.write_text(path)
    else:
        target.write_text(yaml.safe_dump(apply(copy.deepcopy(BASE), kind, path, value)))
    code = main(["validate", str(target)])
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and "Traceback" not in captured.err, (mutation, captured.err)
    if kind == "yaml":
        assert str(target) in lines[0], (mutation, lines[0])
    else:  # the full key path, or its section and the key's name ("driver: give exactly one of rms_velocity ...")
        section, _, key = path.rpartition(".")
        assert path in lines[0] or (section in lines[0] and key in lines[0]), (mutation, lines[0])
