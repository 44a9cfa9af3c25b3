"""The paper's experiment on the bundled sample building: the reproduction targets.

These run the real pipeline: the bundled IFC file, the backend, fusion, the field and the
search, with the navigator's one set of default parameters (nothing per prompt).
"""

from __future__ import annotations

import pytest

import bimnav
from bimnav.experiment import DANGEROUS_PROMPT, SAFE_PROMPT, run_experiment
from navtools import TableBackend


def _targets(result):
    b, s, d = (result.scenario(n).plan for n in ("baseline", "safe", "dangerous"))
    return b, s, d


@pytest.fixture(scope="module")
def embedded():
    try:
        backend = bimnav.language.get_backend("embedded")
        backend.prior(["Wall"])
    except bimnav.language.ModelNotInstalledError as exc:  # pragma: no cover - CI installs it
        pytest.skip(str(exc))
    return backend


@pytest.mark.parametrize("planner", ["mha", "risk"])
def test_embedded_backend_reproduces_the_papers_headline(embedded, planner):
    nav = bimnav.Navigator(bimnav.bim.sample_path(), backend=embedded, cache_dir=False)
    result = run_experiment(nav, bimnav.bim.SAMPLE_START, bimnav.bim.SAMPLE_GOAL, planner=planner)
    b, s, d = _targets(result)
    assert d.mdo >= 1.5 * b.mdo, result.table1()
    assert d.length <= 1.25 * b.length, result.table1()
    assert abs(s.length - b.length) <= 0.01 * b.length, result.table1()
    assert s.mdo >= b.mdo, result.table1()
    assert all(result.checks().values())
    grinder = [sc.plan.coefficients["Grinder"] for sc in result.scenarios]
    assert grinder[1] < grinder[0] < grinder[2]  # safe lowers, dangerous raises


def test_the_papers_own_coefficients_give_the_same_qualitative_result():
    """Table 2/3 of the paper as a fixed backend: priors and the two prompts' evidence."""
    priors = {"Wall": 0.2, "Grinder": 0.8, "Chainsaw": 0.95, "Robot": 0.9, "Chair": 0.6}
    backend = TableBackend(priors, evidence={
        SAFE_PROMPT: {"Wall": 0.02, "Grinder": 0.08, "Chainsaw": 0.09, "Robot": 0.09, "Chair": 0.06},
        DANGEROUS_PROMPT: {"Wall": 0.8, "Grinder": 0.9, "Chainsaw": 1.0, "Robot": 1.0, "Chair": 0.6}})
    nav = bimnav.Navigator(bimnav.bim.sample_path(), backend=backend, cache_dir=False)
    b, s, d = _targets(run_experiment(nav, bimnav.bim.SAMPLE_START, bimnav.bim.SAMPLE_GOAL, planner="risk"))
    assert d.mdo > b.mdo and d.length > b.length
    assert s.length <= d.length and s.mdo >= b.mdo
