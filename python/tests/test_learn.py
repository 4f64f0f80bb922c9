"""The learning loop from Python: the command line's numbers; Ctrl-C after a clean checkpoint."""

import json
import os
import signal
import subprocess
import threading

import numpy as np
import pytest

import nac_sim


def test_learning_gives_the_command_lines_summary(nac_sim_binary, tmp_path):
    ours = nac_sim.learn("toy", episodes=300, seed=3, run_dir=tmp_path / "py_run")
    out = tmp_path / "toy.json"
    subprocess.run(
        [nac_sim_binary, "toy", "--episodes", "300", "--seed", "3", "--no-rrd", "--run-dir", "cli_run", "--summary", out],
        cwd=tmp_path, check=True, capture_output=True,
    )
    cli = json.loads(out.read_text())
    assert ours["summary"]["final_return"] == cli["final_return"]
    assert ours["summary"]["final_parameters"] == cli["final_parameters"]
    assert list(ours["theta"]) == cli["final_parameters"]
    assert len(ours["episodes"]) == len(ours["score"]) > 1


def test_a_baseball_run_improves_the_swing_and_its_theta_is_the_swings(tmp_path):
    run = nac_sim.learn("baseball", episodes=100, seed=1, run_dir=tmp_path / "run")
    assert run["score"][-1] > run["score"][0]
    assert run["summary"]["complete"] is True
    assert (tmp_path / "run" / "checkpoint.json").exists()
    # The learners' θ (the duration learned with the weights) is Swing's θ.
    swing = nac_sim.Swing()
    assert len(run["theta"]) == swing.dim
    learned = swing.evaluate(np.asarray(run["theta"]))
    assert learned["flight_distance_m"] == run["summary"]["final_swing"]["flight_distance_m"]
    assert run["theta"][-1] != 0.0


def test_bad_options_raise(tmp_path):
    with pytest.raises(nac_sim.InputError, match="task"):
        nac_sim.learn("golf", run_dir=tmp_path / "r")
    with pytest.raises(nac_sim.InputError, match="algo"):
        nac_sim.learn("toy", algo="sgd", run_dir=tmp_path / "r")
    with pytest.raises(nac_sim.InputError, match="unknown field"):
        nac_sim.learn("toy", config={"train": {"bogus": 1}}, run_dir=tmp_path / "r")


def test_ctrl_c_raises_keyboard_interrupt_after_a_clean_checkpoint(tmp_path):
    run_dir = tmp_path / "run"
    done = threading.Event()
    # Ctrl-C as Python's default handler takes it, but once: a signal sent again while the run
    # ends (below) must not interrupt the test itself.
    seen = []

    def ctrl_c_once(signum, frame):
        if not seen:
            seen.append(signum)
            raise KeyboardInterrupt

    def interrupt_after_the_first_checkpoint():
        # Ctrl-C once an update has been checkpointed (not after a fixed delay: on a loaded
        # machine the set-up alone may outlast it), again every half second until the run has
        # ended, so that no scheduling of the threads can let the run finish uninterrupted.
        while not done.wait(0.05):
            if (run_dir / "checkpoint.json").exists():
                while not seen and not done.is_set():
                    os.kill(os.getpid(), signal.SIGINT)
                    done.wait(0.5)
                return

    previous = signal.signal(signal.SIGINT, ctrl_c_once)
    watcher = threading.Thread(target=interrupt_after_the_first_checkpoint, daemon=True)
    watcher.start()
    try:
        with pytest.raises(KeyboardInterrupt, match="checkpoint in"):
            nac_sim.learn("baseball", episodes=5000, seed=1, threads=1, run_dir=run_dir)
    finally:
        done.set()
        watcher.join()
        signal.signal(signal.SIGINT, previous)
    checkpoint = json.loads((run_dir / "checkpoint.json").read_text())
    assert 1 <= checkpoint["run"]["update"] < 500


def test_a_run_directory_with_a_planted_link_is_refused_and_its_target_untouched(tmp_path):
    victim = tmp_path / "important.txt"
    victim.write_text("the user's words\n")
    run_dir = tmp_path / "shared_run"
    run_dir.mkdir()
    (run_dir / "lock").symlink_to(victim)
    with pytest.raises(nac_sim.InputError, match="lock"):
        nac_sim.learn("toy", episodes=30, run_dir=run_dir)
    (run_dir / "lock").unlink()
    (run_dir / "checkpoint.json.tmp").symlink_to(victim)
    (run_dir / "checkpoint.json").symlink_to(victim)
    nac_sim.learn("toy", episodes=30, run_dir=run_dir)
    assert victim.read_text() == "the user's words\n"
    assert json.loads((run_dir / "checkpoint.json").read_text())["format"] == "nac-sim checkpoint"


def test_the_human_batter_learns_as_on_the_command_line(nac_sim_binary, tmp_path):
    ours = nac_sim.learn("baseball", episodes=8, seed=1, batter="human", run_dir=tmp_path / "py_run")
    out = tmp_path / "batter.json"
    subprocess.run(
        [nac_sim_binary, "baseball", "--batter", "human", "--episodes", "8", "--seed", "1", "--no-rrd",
         "--run-dir", "cli_run", "--summary", out],
        cwd=tmp_path, check=True, capture_output=True,
    )
    cli = json.loads(out.read_text())
    assert ours["summary"]["final_distance_m"] == cli["final_distance_m"]
    assert ours["summary"]["final_swing"]["sequence"] == cli["final_swing"]["sequence"]
    with pytest.raises(nac_sim.InputError, match="batter"):
        nac_sim.learn("toy", batter="human", run_dir=tmp_path / "r")
