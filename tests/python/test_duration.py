"""vam.plan(objective="duration"): plan.json says so, its cost is the trajectory's duration,
and it is never slower than the length objective's plans at the swept switch costs."""

import pytest

import vam
from conftest import needs_planner

pytestmark = needs_planner


def test_the_duration_objective_returns_the_fastest_plan_with_its_duration_as_cost():
    timing = {"switch_duration": 0.5}
    plan = vam.plan(iterations=300, seed=2, objective="duration", trajectory=timing)
    assert plan["status"] == "solved"
    assert plan["objective"] == "duration"
    assert plan["cost"] == plan["trajectory"]["duration_s"]
    assert plan["duration"]["timed"] >= 1
    for switch_cost in (0.1, 1, 3, 10):
        other = vam.plan(iterations=300, seed=2, switch_cost=switch_cost, trajectory=timing)
        assert "objective" not in other
        assert plan["cost"] <= other["trajectory"]["duration_s"]
    with pytest.raises(Exception, match="objective"):
        vam.plan(iterations=10, objective="fastest")
