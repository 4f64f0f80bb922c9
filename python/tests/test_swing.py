"""The swing as a NumPy function: the same numbers as the command line, in parallel or not."""

import json
import pathlib
import subprocess

import numpy as np
import pytest

import nac_sim


@pytest.fixture(scope="module")
def swing():
    return nac_sim.Swing()


def test_the_imitation_swing_is_the_command_lines(swing, nac_sim_binary, tmp_path):
    out = tmp_path / "swing.json"
    subprocess.run([nac_sim_binary, "swing", "--no-rrd", "--summary", out], cwd=tmp_path, check=True, capture_output=True)
    cli = json.loads(out.read_text())
    ours = swing.evaluate(swing.imitation_parameters())
    for key, value in cli.items():
        if key in ("format", "version", "command"):
            continue
        if key == "urdf":  # resolved from each one's working directory
            assert pathlib.Path(ours[key]).resolve() == pathlib.Path(value).resolve()
            continue
        assert ours[key] == value, key
    assert ours["contact"] and ours["flight_distance_m"] > 1.0


def test_a_batch_is_bit_identical_to_one_by_one_for_any_thread_count(swing):
    rng = np.random.default_rng(7)
    theta = swing.imitation_parameters()
    thetas = np.tile(theta, (6, 1))
    thetas[:, : swing.weight_dim] += rng.normal(0.0, 5.0, size=(6, swing.weight_dim))
    thetas[:, -1] = rng.normal(0.0, 0.05, size=6)  # the log-duration
    one_by_one = [swing.evaluate(t) for t in thetas]
    assert swing.evaluate_batch(thetas, threads=1) == one_by_one
    assert swing.evaluate_batch(thetas, threads=2) == one_by_one
    assert len({s["flight_distance_m"] for s in one_by_one}) > 1


def test_the_recording_is_written(swing, tmp_path):
    path = tmp_path / "swing.rrd"
    summary = swing.record(swing.imitation_parameters(), path)
    assert path.stat().st_size > 10_000
    assert not (tmp_path / "swing.rrd.partial").exists()
    # A recorded swing simulates the whole follow-through for the viewer (more physics steps,
    # as `nac-sim swing --rrd` does); what happened to the ball is the same.
    plain = swing.evaluate(swing.imitation_parameters())
    assert summary["physics_steps"] >= plain["physics_steps"]
    del summary["physics_steps"], plain["physics_steps"]
    assert summary == plain


def test_bad_input_raises_with_the_command_lines_message(swing, tmp_path):
    with pytest.raises(nac_sim.InputError, match=r"theta has 3 values; this swing has dim"):
        swing.evaluate(np.zeros(3))
    bad = swing.imitation_parameters()
    bad[4] = np.nan
    with pytest.raises(nac_sim.InputError, match=r"theta\[4\] is not finite"):
        swing.evaluate(bad)
    with pytest.raises(nac_sim.InputError, match="unknown field `bogus`"):
        nac_sim.Swing(config={"scene": {"bogus": 1}})
    with pytest.raises(nac_sim.InputError, match="no_such.urdf"):
        nac_sim.Swing(urdf=tmp_path / "no_such.urdf")
    (tmp_path / "bad.json").write_text('{"episode_length": -1}')
    with pytest.raises(nac_sim.InputError):
        nac_sim.Swing(config=tmp_path / "bad.json")
    with pytest.raises(nac_sim.InputError, match="config"):
        nac_sim.Swing(config={"scene": {"air": {"drag": float("nan")}}})


def test_a_configuration_dict_means_what_the_file_means(tmp_path):
    config = {"scene": {"air": {"drag": False}}}
    (tmp_path / "c.json").write_text(json.dumps(config))
    a = nac_sim.Swing(config=config)
    b = nac_sim.Swing(config=str(tmp_path / "c.json"))
    theta = a.imitation_parameters()
    assert a.evaluate(theta) == b.evaluate(theta)
    assert a.evaluate(theta)["flight_distance_m"] != nac_sim.Swing().evaluate(theta)["flight_distance_m"]


def test_theta_is_the_learners_weights_then_the_log_duration(swing):
    assert swing.dim == swing.weight_dim + 1 == 57
    names = swing.parameter_names
    assert len(names) == swing.dim and names[0] == "weight[shoulder_yaw][0]" and names[-1] == "log_duration"
    theta = swing.imitation_parameters()
    assert theta[-1] == 0.0
    weights_only = nac_sim.Swing(learn_duration=False)
    assert weights_only.dim == swing.weight_dim
    # The demonstration's duration is the weights-only swing, bit for bit.
    assert swing.evaluate(theta) == weights_only.evaluate(theta[:-1])
    slower = theta.copy()
    slower[-1] = np.log(1.1)
    assert swing.evaluate(slower)["contact_time_s"] > swing.evaluate(theta)["contact_time_s"]
    with_goal = nac_sim.Swing(learn_goal=True)
    assert with_goal.dim == swing.dim + len(swing.joint_names)
    assert with_goal.parameter_names[-1] == f"goal_offset[{swing.joint_names[-1]}]"
    assert swing.duration == pytest.approx(0.736)


def test_the_human_batter_is_the_command_lines(nac_sim_binary, tmp_path):
    batter = nac_sim.Swing(batter="human")
    assert len(batter.joint_names) == 18 and "pelvis_rotation" in batter.joint_names
    out = tmp_path / "batter.json"
    subprocess.run([nac_sim_binary, "swing", "--batter", "human", "--no-rrd", "--summary", out],
                   cwd=tmp_path, check=True, capture_output=True)
    cli = json.loads(out.read_text())
    ours = batter.evaluate(batter.imitation_parameters())
    for key in ("flight_distance_m", "bat_speed_mps", "sequence", "second_hand"):
        assert ours[key] == cli[key], key
    with pytest.raises(nac_sim.InputError, match="batter"):
        nac_sim.Swing(batter="lefty")
