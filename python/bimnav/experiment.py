"""The paper's three-scenario experiment (Experiments & Results; Tables 1-3, Figures 3-6).

On one storey and one start/goal: (1) the baseline shortest path by A* (no field);
(2) one prompt implying a safe environment and (3) one implying a dangerous environment,
each fused alone onto the backend's priors and planned on the field (SMHA* by default,
the paper's planner). Nothing is tuned per prompt: every scenario uses the navigator's one
set of parameters (:class:`bimnav.navigator.NavParams`).

Outputs: Table 1 (path length and MDO, metres), Tables 2 and 3 (prior, new and updated
coefficient per family: the prior, the prompt's evidence, the posterior), and figures:
Figure 3 (the field for no prompt, the dangerous prompt and the safe prompt), Figures 4-6
(the baseline, safe and dangerous paths over their fields, metrics in the legend) and an
overlay of all three paths.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from dataclasses import field as dc_field
from pathlib import Path
from typing import Any

import numpy as np

SAFE_PROMPT = "The environment is incredibly safe"
DANGEROUS_PROMPT = "The environment is incredibly dangerous"

#: The paper's Table 1, for comparison (metres).
PAPER_TABLE1 = {"baseline": (3.286, 0.40), "safe": (3.288, 0.43), "dangerous": (3.922, 0.60)}


@dataclass
class Scenario:
    """One row of Table 1: its prompt (None for the baseline), the plan and the field."""

    name: str
    prompt: str | None
    plan: Any
    field: np.ndarray
    evidence: dict[str, float] = dc_field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        p = self.plan
        return {"name": self.name, "prompt": self.prompt, "planner": p.planner, "length": p.length, "mdo": p.mdo,
                "mean_clearance": p.mean_clearance, "field_integral": p.field_integral,
                "coefficients": p.coefficients, "evidence": self.evidence}


@dataclass
class ExperimentResult:
    """The three scenarios and where their figures went."""

    navigator: Any
    scenarios: list[Scenario]
    figures: list[Path] = dc_field(default_factory=list)

    def scenario(self, name: str) -> Scenario:
        return next(s for s in self.scenarios if s.name == name)

    def checks(self) -> dict[str, bool]:
        """The reproduction targets: the dangerous prompt raises MDO by >= 50% over the
        baseline with length <= 1.25x; the safe prompt keeps length within 1% with MDO >=."""
        b, s, d = (self.scenario(n).plan for n in ("baseline", "safe", "dangerous"))
        return {
            "dangerous_mdo_up_50pct": d.mdo >= 1.5 * b.mdo - 1e-9,
            "dangerous_length_le_1.25x": d.length <= 1.25 * b.length + 1e-9,
            "safe_length_within_1pct": abs(s.length - b.length) <= 0.01 * b.length + 1e-9,
            "safe_mdo_ge_baseline": s.mdo >= b.mdo - 1e-9,
        }

    def table1(self, paper: bool = False) -> str:
        """Table 1: path length and MDO per strategy (metres); ``paper`` adds its numbers."""
        head = f"{'Strategy':<11}{'Path length (m)':>16}{'MDO (m)':>9}"
        if paper:
            head += f"{'paper length':>14}{'paper MDO':>11}"
        rows = [head, "-" * len(head)]
        for s in self.scenarios:
            row = f"{s.name.capitalize():<11}{s.plan.length:>16.3f}{s.plan.mdo:>9.3f}"
            if paper and s.name in PAPER_TABLE1:
                pl, pm = PAPER_TABLE1[s.name]
                row += f"{pl:>14.3f}{pm:>11.2f}"
            rows.append(row)
        return "\n".join(rows)

    def coefficient_table(self, name: str) -> str:
        """Tables 2 (``"safe"``) and 3 (``"dangerous"``): prior, new (the prompt's evidence)
        and updated (the posterior) coefficient per family."""
        s = self.scenario(name)
        head = f"{'BIM family':<22}{'Prior coef.':>12}{'New coef.':>11}{'Updated coef.':>15}"
        rows = [f"{name.capitalize()} prompt: {s.prompt!r}", head, "-" * len(head)]
        for fam, post in s.plan.coefficients.items():
            ev = s.evidence.get(fam)
            rows.append(f"{fam[:21]:<22}{s.plan.priors[fam]:>12.2f}{'-' if ev is None else f'{ev:.2f}':>11}{post:>15.2f}")
        return "\n".join(rows)

    def report(self, paper: bool = False) -> str:
        """Tables 1-3 as text."""
        parts = ["Table 1. Path metrics", self.table1(paper), "",
                 "Table 2. Bayesian update, safe scenario", self.coefficient_table("safe"), "",
                 "Table 3. Bayesian update, dangerous scenario", self.coefficient_table("dangerous")]
        return "\n".join(parts)

    def to_dict(self) -> dict[str, Any]:
        """``{"scenarios": [...], "figures": [...], "checks": {...}}`` (JSON-ready)."""
        return {"scenarios": [s.to_dict() for s in self.scenarios], "figures": [str(p) for p in self.figures],
                "checks": self.checks()}

    def write_figures(self, out_dir: str | os.PathLike[str]) -> list[Path]:
        """Figures 3-6 and the overlay, each at the default size and at 2x."""
        from . import plots

        nav = self.navigator
        out = Path(out_dir)
        base, safe, danger = (self.scenario(n) for n in ("baseline", "safe", "dangerous"))
        fams = nav.scene.families_of + list(nav.observed.values())
        scene = (nav.footprints, fams, nav.scene.rooms)
        vmax = max(float(np.max(s.field)) for s in self.scenarios)
        files: list[Path] = []
        fig = plots.field_figure(nav.grid, [("(a) without any prompt", base.field),
                                            (f"(b) dangerous prompt: {danger.prompt!r}", danger.field),
                                            (f"(c) safe prompt: {safe.prompt!r}", safe.field)], *scene)
        files += plots.save(fig, out / "fig3_fields.png")
        for k, (number, s, title) in enumerate(((4, base, "Baseline path calculated by A*"),
                                                (5, safe, "Calculated path given the safe prompt"),
                                                (6, danger, "Calculated path given the dangerous prompt"))):
            label = plots.path_label(s.name if s.prompt is None else f"{s.name} ({s.plan.planner})", s.plan)
            fig = plots.path_figure(nav.grid, s.field, [(label, s.plan.path)], s.plan.start, s.plan.goal, *scene,
                                    title=title, vmax=vmax, colors=plots.PATH_COLORS[k:])
            files += plots.save(fig, out / f"fig{number}_{s.name}.png")
        paths = [(plots.path_label(s.name, s.plan), s.plan.path) for s in self.scenarios]
        fig = plots.path_figure(nav.grid, base.field, paths, base.plan.start, base.plan.goal, *scene,
                                title="Baseline, safe and dangerous paths (field without prompt)", vmax=vmax)
        files += plots.save(fig, out / "paths.png")
        self.figures = files
        return files


def run_experiment(navigator: Any, start: tuple[float, float], goal: tuple[float, float], *,
                   safe_prompt: str = SAFE_PROMPT, dangerous_prompt: str = DANGEROUS_PROMPT,
                   planner: str = "mha", source: str = "operator", authority: int | None = None,
                   reliability: float = 1.0, out_dir: str | os.PathLike[str] | None = None,
                   snap: float | None = None) -> ExperimentResult:
    """Run the three scenarios on ``navigator`` (its prompts are reset before and after).

    Each prompt is fused alone, from ``source`` with ``authority`` (default: the
    navigator's relax authority, so that a safe prompt may lower coefficients, as in the
    paper's single fully trusted prompter) and ``reliability``. Figures are written to
    ``out_dir`` when given.
    """
    nav = navigator
    auth = nav.relax_authority if authority is None else authority
    nav.reset()
    scenarios = [Scenario("baseline", None, nav.plan(start, goal, planner="astar", snap=snap), nav.field)]
    for name, prompt in (("safe", safe_prompt), ("dangerous", dangerous_prompt)):
        nav.reset()
        rec = nav.tell(prompt, source=source, authority=auth, reliability=reliability)
        scenarios.append(Scenario(name, prompt, nav.plan(start, goal, planner=planner, snap=snap), nav.field,
                                  dict(rec.evidence)))
    nav.reset()
    result = ExperimentResult(nav, scenarios)
    if out_dir is not None:
        result.write_figures(out_dir)
    return result
