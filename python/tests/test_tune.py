"""Ray Tune over the incremental trainer (skfacl.ray.tune): the score is skfacl tune's,
a trial of fixed parameters is skfacl train, ASHA stops trials early, PBT goes on from
copied checkpoints with new parameters, across the two nodes of the cluster of
.ci/ray-cluster (SKFACL_RAY_ADDRESS; those tests are skipped without one)."""

from __future__ import annotations

import json
import os

import pytest

pytest.importorskip("ray.tune")

import skfacl  # noqa: E402
from skfacl.ray import tuning  # noqa: E402

ADDRESS = os.environ.get("SKFACL_RAY_ADDRESS")
on_cluster = pytest.mark.skipif(
    not ADDRESS, reason="needs a Ray cluster (.ci/ray-cluster sets SKFACL_RAY_ADDRESS)"
)


def test_the_score_is_skfacl_tunes(cli, tmp_path):
    cli.run("tune", "--trials", "0", "--seeds", "1", "--episodes", "40", "--quiet",
            "--out", str(tmp_path))
    rows = json.loads((tmp_path / "tune.json").read_text())
    rows = rows["results"] if isinstance(rows, dict) else rows
    default = next(r for r in rows if r["method"] == "sk-facl" and r["candidate"] == 1)
    # skfacl tune's run: case2, no guard, an evaluation every episodes / 20.
    trainer = skfacl.Trainer(preset="case2", guard=False, eval_every=2, seed=0,
                             config=default["config"])
    metrics = tuning.score(trainer.train(40))
    assert metrics["score"] == default["score"]
    assert metrics["miss"] == default["mean_final"]
    assert metrics["miss_exact"] == default["mean_final_exact"]


def test_bad_options_are_refused_before_any_trial():
    with pytest.raises(ValueError, match="scheduler"):
        skfacl.ray.tune("random")
    with pytest.raises(ValueError, match="space: 'lambda'"):
        skfacl.ray.tune(space={"lambda": [0.5]})
    with pytest.raises(ValueError, match="space: sigma"):
        skfacl.ray.tune(space={"sigma": []})
    with pytest.raises(ValueError, match="episodes"):
        skfacl.ray.tune(episodes=0)
    with pytest.raises(ValueError, match="cpus_per_trial"):
        skfacl.ray.tune(cpus_per_trial=0)
    with pytest.raises(ValueError, match="time_budget_s"):
        skfacl.ray.tune(time_budget_s=float("nan"))
    with pytest.raises(ValueError, match="eval_every: .*report_every"):
        skfacl.ray.tune(eval_every=5)
    with pytest.raises(ValueError, match="method: kc"):
        skfacl.ray.tune(method="kc")
    with pytest.raises(TypeError, match="colour"):
        skfacl.ray.tune(colour=1)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    import ray

    # Ray's workers import from the driver's folder: from a folder of its own, they
    # import the installed package, not the sources beside the tests.
    here = os.getcwd()
    os.chdir(tmp_path_factory.mktemp("driver"))
    ray.init(address=ADDRESS, log_to_driver=False, configure_logging=False)
    yield
    ray.shutdown()
    os.chdir(here)


@on_cluster
def test_asha_stops_trials_early_and_a_fixed_trial_is_skfacl_train(cli, cluster, tmp_path):
    # Four trials of sigma alone, then one of the default's own values.
    report = skfacl.ray.tune(
        "asha", num_samples=6, episodes=40, report_every=4, grace_period=8,
        space={"sigma": [0.01, 0.02, 0.1, 0.2]}, seed=1, storage_path=tmp_path / "asha",
        time_budget_s=100,
    )
    finished = [t for t in report.trials if t["episodes"] == 40]
    assert finished and len(finished) < len(report.trials)
    assert report.episodes == sum(t["episodes"] for t in report.trials) < 6 * 40
    assert len({t["node"] for t in report.trials}) == 2, report.trials
    assert report.best_metrics["score"] == min(t["score"] for t in finished)

    facl = skfacl.Trainer(preset="case2").spec["learning"]["facl"]
    own = {k: [facl[k]] for k in tuning.LEARNING_PARAMETERS}
    fixed = skfacl.ray.tune("asha", num_samples=1, episodes=40, report_every=4, space=own,
                            time_budget_s=100,
                            storage_path=tmp_path / "fixed")
    expected = cli.json("train", "--preset", "case2", "--no-guard", "--eval-every", "4",
                        "--episodes", "40", "--quiet")
    assert skfacl.Trainer.load(fixed.best_checkpoint).result().summary == expected


@on_cluster
def test_pbt_goes_on_from_copied_checkpoints_with_new_parameters(cluster, tmp_path):
    report = skfacl.ray.tune(
        "pbt", num_samples=3, episodes=40, report_every=4, perturbation_interval=8,
        seed=2, storage_path=tmp_path / "pbt", time_budget_s=100,
    )
    assert all(t["episodes"] == 40 for t in report.trials)
    # Synchronous PBT: every trial trains its 40 episodes, and some go on with other
    # parameters than they started with.
    assert report.episodes == 3 * 40 == sum(t["episodes"] for t in report.trials)
    assert any(t["changes"] > 0 for t in report.trials), report.trials
    # The best checkpoint is a run with the best trial's last parameters.
    best = skfacl.Trainer.load(report.best_checkpoint)
    facl = best.spec["learning"]["facl"]
    assert {k: facl[k] for k in report.best_config} == report.best_config
    assert best.episodes_done == 40
    assert tuning.score(best.evaluations)["score"] == report.best_metrics["score"]
