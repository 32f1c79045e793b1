"""Trainer.with_learning: a run going on with other learning parameters (what
population-based training's explore step does), against the command line."""

from __future__ import annotations

import pytest

import skfacl

KEYWORDS = {"preset": "case2", "seed": 3, "eval_every": 4, "guard": False}
FLAGS = ["--preset", "case2", "--seed", "3", "--eval-every", "4", "--no-guard"]


def test_changing_nothing_is_the_command_lines_run(cli):
    expected = cli.json("train", *FLAGS, "--episodes", "12", "--quiet")
    trainer = skfacl.Trainer(**KEYWORDS)
    trainer.train(5)
    trainer = trainer.with_learning()
    trainer.train(7)
    assert trainer.result().summary == expected


def test_new_parameters_are_the_runs_and_its_checkpoints():
    trainer = skfacl.Trainer(**KEYWORDS)
    trainer.train(6)
    before = trainer.spec["learning"]["facl"]
    changed = trainer.with_learning(critic_rate=0.05, actor_rate=0.02, sigma=0.1, gamma=0.9)
    facl = changed.spec["learning"]["facl"]
    assert {k: facl[k] for k in ("critic_rate", "actor_rate", "sigma", "gamma")} == {
        "critic_rate": 0.05, "actor_rate": 0.02, "sigma": 0.1, "gamma": 0.9}
    # Everything else of the configuration stays, and so does the original trainer.
    assert {k: v for k, v in facl.items() if k not in ("critic_rate", "actor_rate", "sigma", "gamma")} \
        == {k: v for k, v in before.items() if k not in ("critic_rate", "actor_rate", "sigma", "gamma")}
    assert trainer.spec["learning"]["facl"] == before
    assert changed.episodes_done == 6 and changed.evaluations == trainer.evaluations
    # The checkpoint reads back with the new configuration.
    assert skfacl.Trainer.from_bytes(changed.to_bytes()).spec == changed.spec
    a, b = trainer.train(8), changed.train(8)
    assert a[:2] == b[:2] and a != b


def test_new_parameters_at_the_start_are_a_run_of_that_configuration():
    # A new run with other values (a trial's start) is the run configured with them.
    learning = skfacl.Trainer(**KEYWORDS).spec["learning"]
    learning["facl"].update(critic_rate=0.02, sigma=0.05)
    configured = skfacl.Trainer(**{**KEYWORDS, "config": learning})
    changed = skfacl.Trainer(**KEYWORDS).with_learning(critic_rate=0.02, sigma=0.05)
    configured.train(9)
    changed.train(9)
    assert changed.to_bytes() == configured.to_bytes()


def test_bad_parameters_are_refused_naming_them():
    trainer = skfacl.Trainer(**KEYWORDS)
    with pytest.raises(ValueError, match="critic_rate"):
        trainer.with_learning(critic_rate=1.5)
    with pytest.raises(ValueError, match="sigma"):
        trainer.with_learning(sigma=float("nan"))
    with pytest.raises(ValueError, match="gamma"):
        trainer.with_learning(gamma=2.0)
    with pytest.raises(TypeError, match="actor_rate"):
        trainer.with_learning(actor_rate="fast")
    with pytest.raises(ValueError, match="method"):
        skfacl.Trainer(preset="case2", method="kc").with_learning(sigma=0.1)
