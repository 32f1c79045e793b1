"""The incremental trainer against the command line: any split of the episodes,
through checkpoints or not, gives the bits of `skfacl train`."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import skfacl

RUNS = [
    # (Trainer keywords, command-line flags but --episodes)
    (
        {"preset": "case2", "method": "sk-facl", "seed": 5, "eval_every": 7,
         "guard_every": 9, "guard_episodes": 3},
        ["--preset", "case2", "--method", "sk-facl", "--seed", "5", "--eval-every", "7",
         "--guard-every", "9", "--guard-episodes", "3"],
    ),
    (
        {"preset": "case1", "method": "facl", "facl_base": "abs", "config": "paper",
         "seed": 1, "dv": 0.2, "guard": False, "eval_every": 5},
        ["--preset", "case1", "--method", "facl", "--facl-base", "abs", "--config", "paper",
         "--seed", "1", "--dv", "0.2", "--no-guard", "--eval-every", "5"],
    ),
]


@pytest.mark.parametrize("keywords, flags", RUNS)
@pytest.mark.parametrize("split", [[25], [1, 24], [9, 9, 7], [13, 12]])
def test_any_split_is_the_command_lines_run(cli, tmp_path, keywords, flags, split):
    saved = tmp_path / "cli.json"
    expected = cli.json("train", *flags, "--episodes", "25", "--quiet", "--save", str(saved))
    trainer = skfacl.Trainer(**keywords)
    assert trainer.evaluations == [expected["evaluations"][0]]
    for k, part in enumerate(split):
        evaluations = trainer.train(part)
        if k % 2 == 1:
            # Half of the parts start from a checkpoint: a file, or bytes (pickle).
            path = tmp_path / f"checkpoint-{k}.json"
            trainer.save(path)
            trainer = skfacl.Trainer.load(path)
        elif k > 0:
            trainer = pickle.loads(pickle.dumps(trainer))
    assert trainer.episodes_done == 25
    assert evaluations == expected["evaluations"]
    result = trainer.result()
    assert result.summary == expected
    mine = tmp_path / "python.json"
    result.save(mine)
    assert mine.read_bytes() == saved.read_bytes()
    assert trainer.policy().to_dict() == skfacl.load_policy(saved).to_dict()
    # The result leaves the trainer as it was: it goes on as a longer run.
    trainer.train(5)
    longer = cli.json("train", *flags, "--episodes", "30", "--quiet")
    assert trainer.result().summary == longer


def test_a_command_line_checkpoint_goes_on_in_python_and_back(cli, tmp_path):
    keywords, flags = RUNS[0]
    checkpoint = tmp_path / "cli-checkpoint.json"
    cli.run("train", *flags, "--episodes", "10", "--quiet", "--checkpoint", str(checkpoint))
    trainer = skfacl.Trainer.load(checkpoint)
    assert trainer.episodes_done == 10
    assert trainer.spec["seed"] == 5
    trainer.train(8)
    trainer.save(checkpoint)
    # The same bytes as the command line's own checkpoint at 18 episodes.
    own = tmp_path / "own.json"
    cli.run("train", *flags, "--episodes", "18", "--quiet", "--checkpoint", str(own))
    assert checkpoint.read_bytes() == own.read_bytes()
    resumed = cli.json("train", *flags, "--episodes", "25", "--quiet",
                       "--resume-from", str(checkpoint))
    assert resumed == cli.json("train", *flags, "--episodes", "25", "--quiet")
    result = skfacl.Trainer(**keywords)
    result.train(25)
    assert result.result().summary == resumed
    assert np.array_equal(result.result().min_distance,
                          skfacl.train(episodes=25, **keywords).min_distance)


def test_bad_checkpoints_and_options_name_them(tmp_path):
    trainer = skfacl.Trainer(preset="case2", seed=1, guard=False)
    trainer.train(3)
    data = trainer.to_bytes()
    with pytest.raises(ValueError, match="data: .*truncated or damaged"):
        skfacl.Trainer.from_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="format version 7"):
        skfacl.Trainer.from_bytes(data.replace(b'"version":1', b'"version":7', 1))
    with pytest.raises(TypeError, match="data"):
        skfacl.Trainer.from_bytes("text")
    with pytest.raises(ValueError, match="path: .*missing.json"):
        skfacl.Trainer.load(tmp_path / "missing.json")
    with pytest.raises(ValueError, match="episodes"):
        trainer.train(0)
    with pytest.raises(ValueError, match="episodes"):
        skfacl.Trainer(preset="case2").result()
    with pytest.raises(TypeError, match="colour"):
        skfacl.Trainer(colour=1)
    with pytest.raises(ValueError, match="guard_every"):
        skfacl.Trainer(guard_every=0)
    assert repr(trainer) == "Trainer(method='sk-facl', scenario='case2', seed=1, episodes_done=3)"
