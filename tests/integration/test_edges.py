"""The edges of the command line (issue 20): no stale checkpoint, no silent change, no traceback,
no overwritten foreign file, messages that match."""
import errno
import pydoc
import shutil

import netCDF4
import pytest
import yaml

import granflow
import granflow.energy_balance
import granflow.simulation
from granflow.cli import main
from granflow.commands.run import summary_lines
from granflow.config import parse_yaml, read_yaml
from granflow.errors import InputError
from granflow.io.checkpoint import checkpoint_path
from tests.conftest import CONFIGS, ROOT

PAPER = str(CONFIGS / "sheikh2015.yaml")
SHORT = ["--set", "run.settle=0", "--set", "run.duration=0.004", "--set", "grains.count=10"]
WORKED = ["--set", "run.settle=0.005", "--set", "run.duration=0.01"]
"""A short run in which the base does work on the grains."""
CHECKPOINTED = [*SHORT, "--set", "output.checkpoint_interval=0.001"]
IMPACT = ["impact", "--law", "kuwabara_kono", "--velocity", "0.54", "--effective-mass", "6.74e-6",
          "--param", "stiffness=1.47e7"]


def one_line_error(capsys, argv, code=2):
    """Run ``argv``; assert exit ``code`` and one error line (no traceback); return that line."""
    assert main(argv) == code
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if not line.startswith("granflow: warning:")]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.fixture
def interrupted(monkeypatch, capsys):
    """``interrupted(output, *argv, config=PAPER)``: a run of ``config`` with ``argv`` into
    ``output`` killed right after its first checkpoint of the measurement (its checkpoint stays,
    as after kill -9)."""
    real = granflow.simulation.write_checkpoint

    def write_then_die(output, state):
        real(output, state)
        if state["accumulators"][4]:
            raise KeyboardInterrupt

    def run(output, *argv, config=PAPER):
        monkeypatch.setattr(granflow.simulation, "write_checkpoint", write_then_die)
        try:
            assert main(["run", str(config), "-o", str(output), *argv]) == 130
        finally:
            monkeypatch.setattr(granflow.simulation, "write_checkpoint", real)
        capsys.readouterr()
        assert checkpoint_path(output).exists()

    return run


def test_a_fresh_run_removes_the_stale_checkpoint_of_its_output(tmp_path, capsys, interrupted):
    out = tmp_path / "run.nc"
    interrupted(out, *CHECKPOINTED)  # a 100 Hz run, killed
    assert main(["run", PAPER, "-o", str(out), *SHORT, "--set", "driver.frequency=50"]) == 0  # 50 Hz, afresh
    assert not checkpoint_path(out).exists()
    capsys.readouterr()
    message = one_line_error(capsys, ["run", PAPER, "-o", str(out), *CHECKPOINTED, "--resume"])
    assert "the run is finished, nothing to resume" in message


def test_resume_refuses_a_checkpoint_of_another_file(tmp_path, capsys, interrupted):
    killed, other = tmp_path / "killed.nc", tmp_path / "other.nc"
    interrupted(killed, *CHECKPOINTED)
    interrupted(other, *CHECKPOINTED, "--set", "driver.frequency=50")
    shutil.copy(checkpoint_path(killed), checkpoint_path(other))  # the 100 Hz checkpoint beside the 50 Hz file
    message = one_line_error(capsys, ["run", PAPER, "-o", str(other), *CHECKPOINTED, "--resume"])
    assert message.startswith(f"granflow: error: {other}: the checkpoint does not belong to this file")


def test_resume_with_a_different_config_names_the_key(tmp_path, capsys, interrupted):
    out = tmp_path / "run.nc"
    interrupted(out, *CHECKPOINTED)
    message = one_line_error(capsys, ["run", PAPER, "-o", str(out), *CHECKPOINTED, "--set", "driver.frequency=50",
                                      "--resume"])
    assert message.startswith("granflow: error: driver.frequency: differs from the run being resumed")


def test_a_finished_run_leaves_no_checkpoint_and_is_not_resumed(tmp_path, capsys):
    out = tmp_path / "run.nc"
    assert main(["run", PAPER, "-o", str(out), *CHECKPOINTED]) == 0
    assert not checkpoint_path(out).exists()
    capsys.readouterr()
    assert "the run is finished" in one_line_error(capsys, ["run", PAPER, "-o", str(out), *CHECKPOINTED, "--resume"])


def test_an_interrupted_run_resumes_to_the_uninterrupted_file(tmp_path, interrupted):
    whole, killed = tmp_path / "whole.nc", tmp_path / "killed.nc"
    assert main(["run", PAPER, "-o", str(whole), *CHECKPOINTED]) == 0
    interrupted(killed, *CHECKPOINTED)
    assert main(["run", PAPER, "-o", str(killed), *CHECKPOINTED, "--resume"]) == 0
    with netCDF4.Dataset(whole) as a, netCDF4.Dataset(killed) as b:
        assert a.run_id == b.run_id and (a["position"][:] == b["position"][:]).all()
        assert float(a["mean_base_power_per_area"][...]) == float(b["mean_base_power_per_area"][...])


@pytest.mark.parametrize("interval, duration", [("1", "0.02"), ("0.015", "0.02"), ("3e-3", "0.01")])
def test_an_interval_that_does_not_fit_the_duration_names_both_keys(capsys, interval, duration):
    message = one_line_error(capsys, ["validate", PAPER, "--set", f"output.interval={interval}",
                                      "--set", f"run.duration={duration}"])
    assert "output.interval" in message and "run.duration" in message


def test_what_was_asked_is_what_is_measured(tmp_path, capsys):
    out = tmp_path / "run.nc"
    assert main(["run", PAPER, "-o", str(out), *SHORT, "--set", "output.interval=2e-3"]) == 0
    with netCDF4.Dataset(out) as ds:
        assert float(ds["measurement_time"][...]) == pytest.approx(0.004, rel=1e-3) and ds["time"].size == 3


def test_checkpoints_more_often_than_frames_are_refused(capsys):
    message = one_line_error(capsys, ["validate", PAPER, "--set", "output.checkpoint_interval=1e-9"])
    assert message.startswith("granflow: error: output.checkpoint_interval: 1e-09 s is shorter than output.interval")


def test_an_interval_shorter_than_the_step_is_refused(capsys):
    message = one_line_error(capsys, ["validate", PAPER, "--set", "output.interval=1e-8", "--set", "run.duration=1e-6"])
    assert message.startswith("granflow: error: output.interval: 1e-08 s is shorter than the time step")


def test_an_unresolvable_damping_is_refused_before_the_run(capsys):
    law = "{type: kuwabara_kono, stiffness: 1.47e7, damping: 1.0e6, reference_velocity: 0.54}"
    message = one_line_error(capsys, ["run", PAPER, "--set", f"contacts.grain_base={law}"])
    assert message.startswith("granflow: error: contacts.grain_base.damping: the damping time") and "2.42e-09 s" in message
    message = one_line_error(capsys, ["validate", PAPER, "--set", "contacts.grain_grain.restitution=0.001"])
    assert message.startswith("granflow: error: contacts.grain_grain.restitution: the damping time")


def test_impact_refuses_a_damping_its_step_cannot_resolve(capsys):
    message = one_line_error(capsys, [*IMPACT, "--param", "damping=1e9"])
    assert message.startswith("granflow: error: --param damping: the damping time")
    assert main([*IMPACT, "--param", "damping=3000"]) == 0  # e = 0.013: strongly damped, still resolved
    assert 0.0 < float(capsys.readouterr().out.split()[2]) < 0.02


def test_an_energy_balance_beyond_the_tolerance_is_a_warning(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(granflow.energy_balance, "TOLERANCE", 1e-12)
    assert main(["run", PAPER, "-o", str(tmp_path / "run.nc"), *WORKED]) == 0
    warnings = [line for line in capsys.readouterr().err.splitlines() if "energy balance" in line]
    assert len(warnings) == 1 and warnings[0].startswith("granflow: warning: the energy balance misses by")


def test_a_run_within_the_tolerance_draws_no_warning(tmp_path, capsys):
    assert main(["run", PAPER, "-o", str(tmp_path / "run.nc"), *WORKED]) == 0
    assert "energy balance misses" not in capsys.readouterr().err


@pytest.mark.parametrize("argv, start", [
    (["run", PAPER, "-o", "{tmp}"], "{tmp}: is a directory"),
    (["run", PAPER, "-o", "{tmp}/no/such/folder/run.nc"], "{tmp}/no/such/folder/run.nc: the folder"),
    (["run", PAPER, "-o", "/proc/run.nc", *SHORT], "/proc/run.nc: cannot write the output"),
    ([*IMPACT, "--param", "damping=61", "--dt", "1e-3"], "--dt: 0.001 s resolves the contact (t_c = 4.22e-05 s) in 0.0422"),
    ([*IMPACT[:4], "1e-300", *IMPACT[5:], "--param", "damping=61", "--dt", "1e-3"], "--dt: 0.001 s resolves the contact"),
    ([*IMPACT, "--param", "damping=61", "--dt", "-1"], "--dt: must be > 0, got -1.0"),
    ([*IMPACT[:-1], "stiffness=1e300", "--param", "damping=1"], "--param: the contact time of KuwabaraKono"),
    ([*IMPACT, "--param", "damping=1", "--param", "=3"], "--param '=3': expected NAME=VALUE"),
    (["validate", PAPER, "--set", "integrator={type: gear, values: 4}"], "integrator.values: must be in [5, 6]"),
    (["validate", PAPER, "--set", "contacts.grain_base.stiffness=1e300"], "contacts.grain_base: the contact time"),
    (["bench", "--config", PAPER, "--repeats", "0"], "--repeats: must be at least 1, got 0"),
    (["bench", "--config", PAPER, "--repeats", "-1"], "--repeats: must be at least 1, got -1"),
    (["bench", "--config", PAPER, "--backends", "numpy,cuda"], "--backends: 'cuda' is not a backend"),
    (["validate", "{tmp}/binary.yaml"], "{tmp}/binary.yaml: not a YAML text file"),
    (["impact", "--law", "nope", "--velocity", "1", "--effective-mass", "1"], "--law: unknown contact law 'nope'"),
    ([*IMPACT, "--restitution", "0.5", "--param", "damping=3"], "--restitution: give either --restitution or --param"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv, start):
    (tmp_path / "binary.yaml").write_bytes(bytes(range(256)) * 4)
    argv = [arg.replace("{tmp}", str(tmp_path)) for arg in argv]
    assert one_line_error(capsys, argv).startswith("granflow: error: " + start.replace("{tmp}", str(tmp_path)))


def test_a_full_device_is_one_line_and_exit_2(tmp_path, capsys, monkeypatch):
    from granflow.io.netcdf import NetcdfWriter

    def full(self, frame):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(NetcdfWriter, "write_frame", full)
    message = one_line_error(capsys, ["run", PAPER, "-o", str(tmp_path / "run.nc"), *SHORT])
    assert message == f"granflow: error: {tmp_path / 'run.nc'}: cannot write the output (No space left on device)"


def test_the_python_impact_refuses_a_negative_velocity():
    with pytest.raises(InputError, match="^velocity: must be > 0, got -0.54"):
        granflow.impact("hertz", -0.54, 6.74e-6, stiffness=1.47e7)


@pytest.mark.parametrize("content", [b"my notes\n", None])
def test_a_file_granflow_did_not_write_is_never_overwritten(tmp_path, capsys, content):
    target = tmp_path / "precious.nc"
    if content is None:  # a netCDF file of someone else's
        with netCDF4.Dataset(target, "w") as ds:
            ds.createDimension("time", 2)
            ds.createVariable("base_position", "f8", ("time",))[:] = [1.0, 2.0]
        content = target.read_bytes()
    else:
        target.write_bytes(content)
    message = one_line_error(capsys, ["run", PAPER, "-o", str(target), *SHORT])
    assert message.startswith(f"granflow: error: {target}: exists and is not a granflow run output")
    assert target.read_bytes() == content


def test_a_granflow_run_output_is_replaced_by_a_fresh_run(tmp_path):
    out = tmp_path / "run.nc"
    assert main(["run", PAPER, "-o", str(out), *SHORT, "--set", "driver.frequency=50"]) == 0
    assert main(["run", PAPER, "-o", str(out), *SHORT]) == 0
    with netCDF4.Dataset(out) as ds:
        assert yaml.safe_load(ds.config)["driver"]["frequency"] == 100.0


def _subset(shown, actual, path="README"):
    """Assert every value of ``shown`` is in ``actual`` with the same value (lists: equal)."""
    if isinstance(shown, dict):
        assert isinstance(actual, dict), path
        for key, value in shown.items():
            assert key in actual, f"{path}.{key} is not in the config"
            _subset(value, actual[key], f"{path}.{key}")
    else:
        assert shown == actual, f"{path}: README {shown!r}, config {actual!r}"


def test_the_readme_config_excerpt_is_the_shipped_config():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    section = readme[readme.index("## A config, section by section"):]
    excerpt = section[section.index("```yaml") + len("```yaml"):section.index("```", section.index("```yaml") + 7)]
    shown = parse_yaml(excerpt, "README.md")
    _subset(shown, read_yaml(CONFIGS / "sheikh2015.yaml"))
    assert shown["output"]["checkpoint_interval"] == 0.5


def test_set_ignores_spaces_around_key_and_value():
    config = granflow.load_config(PAPER, [" run.duration = 0.1", "driver . frequency=50 "])
    assert (config.run.duration, config.driver.frequency) == (0.1, 50.0)


def test_summary_lines_say_n_a_and_format_counts():
    nan = float("nan")
    summary = {"mean_heat_flux": 0.0, "mean_heat_flux_stderr": nan, "grain_base_collisions": 7 / 3,
               "energy_balance_residual": nan, **{f"fraction_type_{k}": nan for k in ("I", "II", "extended_II")},
               **{f"heat_flux_share_type_{k}": nan for k in ("I", "II", "extended_II")}}
    text = "\n".join(summary_lines(summary))
    assert "nan" not in text and "(2.33 grain-base contact episodes)" in text
    assert "flux share n/a" in text and "energy balance residual = n/a" in text
    summary["grain_base_collisions"] = 272
    assert "(272 grain-base contact episodes)" in summary_lines(summary)[0]


def test_help_shows_the_simulation():
    assert "class Simulation" in pydoc.plain(pydoc.render_doc(granflow))
