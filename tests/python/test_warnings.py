"""Warnings for options that have no effect, and for thresholds that make little sense:
the cases `vam plan` warns about, in the same words with the Python names
(docs/conventions.md section 6); a normal call warns about nothing."""

import warnings

import pytest

import vam
from conftest import needs_planner, run_cli

QUERY = ((4.6, 2.6, 12), (5.5, 2.7, 22))
ALONG = [(4.6, 2.6, 12.0), (5.2, 3.0, 18.0), (5.5, 2.7, 22.0)]


def test_the_categories_are_user_warnings():
    assert issubclass(vam.OptionWarning, UserWarning)
    assert issubclass(vam.IneffectiveOptionWarning, vam.OptionWarning)


@needs_planner
def test_the_planners_options_with_along_have_no_effect():
    with pytest.warns(vam.IneffectiveOptionWarning,
                      match=r"^planner and seed have no effect with along: the given pose path is scheduled, "
                            r"not planned$"):
        plan = vam.plan(along=ALONG, planner="RRTConnect", seed=3)
    assert plan["status"] == "solved" and plan["planner"] == "schedule"
    with pytest.warns(vam.IneffectiveOptionWarning, match=r"^time, iterations, max_memory and objective have no"):
        vam.plan(along=ALONG, time=2, iterations=10, max_memory=100, objective="clearance")


@needs_planner
def test_time_beside_iterations_has_no_effect():
    with pytest.warns(vam.IneffectiveOptionWarning,
                      match=r"^time has no effect with iterations: the work budget replaces the time limit$"):
        vam.plan(*QUERY, iterations=300, time=5)


@needs_planner
def test_the_words_are_the_programs(cli, tmp_path):
    (tmp_path / "along.csv").write_text("x,y,phi_deg\n" + "".join(f"{x},{y},{p}\n" for x, y, p in ALONG))
    p = run_cli(cli, ["plan", "--along", "along.csv", "--planner", "RRTConnect", "--seed", "3", "--max-memory", "100"],
                cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    theirs = [line[len("vam: warning: "):] for line in p.stderr.splitlines() if line.startswith("vam: warning: ")]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        vam.plan(along=ALONG, planner="RRTConnect", seed=3, max_memory=100)
    ours = [str(w.message) for w in caught if issubclass(w.category, vam.OptionWarning)]
    assert ours == [line.replace("--max-memory", "max_memory").replace("--", "") for line in theirs]
    assert len(ours) == 1


def test_a_max_psi_in_radians_is_pointed_out():
    mech = vam.Mechanism()
    with pytest.warns(vam.OptionWarning, match=r"^max_psi is in degrees: psi < 1\.3 deg holds almost nowhere, .*"
                                               r"that is max_psi=74\.48$"):
        r = mech.indices(5.0, 2.9, 0.0, max_psi=1.3)
    assert not r["valid"].any()
    with pytest.warns(vam.OptionWarning, match=r"^max_psi=3 deg leaves few valid poses"):
        mech.indices(5.0, 2.9, 0.0, max_psi=3)


@needs_planner
def test_a_plan_in_radians_warns_before_it_is_refused():
    with pytest.warns(vam.OptionWarning, match="max_psi is in degrees"):
        with pytest.raises(ValueError):
            vam.plan(*QUERY, iterations=100, max_psi=1.3)


@needs_planner
def test_a_warning_filter_can_make_it_an_error():
    with warnings.catch_warnings():
        warnings.simplefilter("error", vam.IneffectiveOptionWarning)
        with pytest.raises(vam.IneffectiveOptionWarning):
            vam.plan(along=ALONG, seed=3)


def test_normal_calls_warn_about_nothing():
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any warning fails the test
        vam.Mechanism().indices(5.0, 2.9, 0.0)
        vam.Mechanism().indices(5.0, 2.9, 0.0, max_psi=60)
        if hasattr(vam, "plan"):
            plan = vam.plan(*QUERY, iterations=300, seed=2, planner="vamrm")
            vam.plan(*QUERY, time=0.5)
            vam.plan(along=ALONG, switch_cost=2)
            vam.plan(*QUERY, iterations=300, trajectory={"max_joint_jerk": 500, "dt": 0.05})
            vam.plan(*QUERY, iterations=300, schedule="time")
            vam.trajectory(plan, dt=0.05)
