"""The navigator: one object that does the paper's whole job.

BIM model -> family-tagged footprints -> backend priors -> prompts fused by
:class:`bimnav.Belief` -> exponential potential field -> search -> path + metrics.

Geometry is computed once: the occupancy for a round robot and a per-(family, room)
field model whose distances are cached by the core. A prompt (:meth:`Navigator.tell`)
only re-weights that model, so replanning after it computes no distance. Objects from
perception (:meth:`~Navigator.observe`, :meth:`~Navigator.move`, :meth:`~Navigator.forget`)
touch only the cells within their reach.

Thread safety: every mutation (``tell``, ``update``, ``observe``, ``move``, ``forget``,
``reset``) holds one lock. ``plan`` takes an immutable snapshot (read-only field and
occupancy arrays, coefficients, prompt records) under that lock, then searches without it,
so threads may plan in parallel (the core releases the GIL) and each plan sees one
consistent state. Two threads planning on one navigator give the same answers as one.

Frames and units: world x/y in metres in the storey's frame; grid arrays ``[row, col] =
[y, x]``; coefficients in [0, 1]; the field ``G`` is dimensionless.
"""

from __future__ import annotations

import itertools
import os
import threading
import time
from dataclasses import asdict, dataclass, replace
from typing import Any

import numpy as np

from . import grid as _grid
from ._dynamic import DynamicLayer
from ._errors import InvalidParamsError
from ._params import NavParams
from ._plan import Plan, PromptRecord
from ._observed import ObservedObjects
from ._prior_cache import PriorCache
from .bim.cache import file_hash
from ._scene import Scene, load_scene

PLANNERS = ("astar", "mha", "risk")
__all__ = ["Navigator", "NavParams", "Plan", "PromptRecord", "PLANNERS"]
DIRECT = "<direct evidence>"  # the prompt text recorded for evidence given without a prompt


@dataclass(frozen=True)
class _Snapshot:
    version: int
    field: np.ndarray
    blocked: np.ndarray
    footprints: list[Any]
    native_footprints: Any  # the same, validated once for the core (bimnav.grid.Footprints)
    coefficients: dict[str, float]
    room_coefficients: dict[tuple[str, str | None], float]
    prompts: tuple[PromptRecord, ...]


class Navigator(ObservedObjects):
    """Plan safe paths in one storey of a building model, steered by prompts.

    ``model``: a file path (anything :func:`bimnav.load` reads), a loaded building, or a
    storey. ``storey``: name or index (default: the storey with objects nearest elevation 0).
    ``backend``: ``"embedded"`` (offline), ``"openai:MODEL"``, ``"ollama:MODEL"`` or a
    backend object. ``resolution`` and ``robot_radius`` in metres; ``slicing`` and
    ``height`` go to :func:`bimnav.load`. ``params`` (:class:`NavParams`) or keyword
    overrides such as ``gamma=3.0``. ``relax_authority``: the authority a source needs to
    lower a coefficient below its prior. ``cache_dir``: where priors are cached (``None``
    the bimnav cache dir, ``False`` off).
    """

    def __init__(self, model: Any, storey: str | int | None = None, backend: Any = "embedded", *,
                 resolution: float = 0.05, robot_radius: float = 0.2, slicing: str = "plane",
                 height: float = 0.3, margin: float = 0.5, params: NavParams | None = None,
                 relax_authority: int = 1, context: str | None = None,
                 cache_dir: str | os.PathLike[str] | bool | None = None,
                 load_options: dict[str, Any] | None = None, **overrides: Any) -> None:
        from . import language

        self.params = replace(params or NavParams(), **overrides)
        if not (np.isfinite(robot_radius) and robot_radius >= 0):
            raise InvalidParamsError(f"robot_radius must be a finite number >= 0 metres, got {robot_radius}")
        self.robot_radius = float(robot_radius)
        options = {"cache": True if cache_dir is None else cache_dir, **(load_options or {})}
        self.scene: Scene = load_scene(model, storey, resolution=resolution, margin=margin, slicing=slicing,
                                       height=height, load_options=options)
        self.grid = self.scene.grid
        self.backend = language.get_backend(backend)
        self.context = context or self.scene.context()
        self._lock = threading.RLock()
        self._version = 0
        self._snapshot: _Snapshot | None = None
        self._last: dict[tuple[Any, ...], Any] = {}
        self._prompts: list[PromptRecord] = []

        p = self.params
        self._static_blocked = self.scene.occupancy(self.robot_radius)
        self._static_fps = _grid.Footprints(self.scene.footprints)
        # Distances, once: one field-model group per (family, room) pair.
        self._model = self.grid.field_model(self._static_fps, self.scene.group_names, d_max=p.d_max, decay=p.decay)
        self._groups: dict[tuple[str, str | None], str] = dict(self.scene.groups)
        self._dynamic = DynamicLayer(self.grid, self.robot_radius)
        self._ids = itertools.count(1)
        path = self.scene.path
        self._prior_cache = PriorCache(cache_dir, file_hash(path) if path else None)
        self.priors: dict[str, float] = self._prior_cache.get(self.backend, self.scene.families, self.context)
        self.relax_authority = relax_authority
        self.belief = self._new_belief()
        self._blocked = self._static_blocked.copy()
        self._field = np.zeros(self.grid.shape)
        self._shared: set[str] = set()  # private arrays a published snapshot views
        self._coefs: dict[tuple[str, str | None], float] = {}
        self._stale = True  # the field needs a re-weight before the next snapshot

    # ------------------------------------------------------------------ state
    @property
    def families(self) -> list[str]:
        """Families present (static and observed), in first-seen order."""
        return list(self.priors)

    @property
    def coefficients(self) -> dict[str, float]:
        """Posterior danger per family, in [0, 1]."""
        with self._lock:
            return self._snap().coefficients

    @property
    def field(self) -> np.ndarray:
        """The current potential field, (ny, nx), read-only."""
        with self._lock:
            return self._snap().field

    @property
    def blocked(self) -> np.ndarray:
        """The current occupancy for the robot (static and observed), (ny, nx) bool, read-only."""
        with self._lock:
            return self._snap().blocked

    @property
    def footprints(self) -> list[Any]:
        """Every obstacle footprint now: the storey's, then the observed ones (world metres)."""
        with self._lock:
            return list(self._snap().footprints)

    @property
    def prompts(self) -> tuple[PromptRecord, ...]:
        with self._lock:
            return tuple(self._prompts)

    def _room_coefficients(self) -> dict[tuple[str, str | None], float]:
        """The coefficient of every (family, room) pair present, and of every family."""
        keys = dict.fromkeys(self._groups)
        keys.update(dict.fromkeys((f, None) for f in self.priors))
        return {k: float(self.belief.coefficient(*k)) for k in keys}

    def _weights(self, coef: float) -> tuple[float, float]:
        """(gain, d_max) of an object whose (family, room) coefficient is ``coef``."""
        p = self.params
        return (p.base_gain * coef, p.d_max) if p.mode == "k_rep" else (p.base_gain, coef * p.d_max)

    def _reweight(self) -> None:
        """Evaluate the cached field model for the current coefficients (no distances)."""
        coefs = self._room_coefficients()
        weights = {group: self._weights(coefs[key]) for key, group in self._groups.items()}
        field = self._model.evaluate({g: w[0] for g, w in weights.items()}, {g: w[1] for g, w in weights.items()})
        self._field = np.ascontiguousarray(field, dtype=np.float64)  # a fresh array from the core
        self._shared.discard("field")
        self._coefs = coefs
        self._stale = False

    def _apply(self, obj: Any, sign: float) -> None:
        """Add (+1) or subtract (-1) one observed object's field, within its reach only."""
        if self._stale:
            return  # the next re-weight covers it
        gain, d_max = self._weights(self._coefs[(obj.family, obj.room)])
        self._model.apply(obj.model_id, self._own("field"), gain, d_max, sign)

    def _reblock(self, obj: Any) -> None:
        """Refresh the occupancy on one observed object's window."""
        rows, cols = obj.rows, obj.cols
        self._own("blocked")[rows, cols] = self._static_blocked[rows, cols] | (self._dynamic.count[rows, cols] > 0)

    def _own(self, name: str) -> np.ndarray:
        """The private ``field`` or ``blocked`` array, copied first if a snapshot shares it
        (copy on write: a published snapshot never changes)."""
        attr = f"_{name}"
        if name in self._shared:
            setattr(self, attr, getattr(self, attr).copy())
            self._shared.discard(name)
        return getattr(self, attr)

    def _snap(self) -> _Snapshot:
        """The current state as read-only copies, rebuilt only after a mutation."""
        snap = self._snapshot
        if snap is not None and snap.version == self._version:
            return snap
        if self._stale:
            self._reweight()
        field, blocked = self._field.view(), self._blocked.view()  # read-only views, shared
        field.setflags(write=False)
        blocked.setflags(write=False)
        self._shared = {"field", "blocked"}
        post = self.belief.posterior
        fps = self.scene.footprints + self._dynamic.footprints()
        native = _grid.Footprints(fps) if self._dynamic.objects else self._static_fps
        snap = _Snapshot(self._version, field, blocked, fps, native, {f: float(post[f]) for f in self.priors}, dict(self._coefs), tuple(self._prompts))
        self._snapshot = snap
        return snap

    def _bump(self, reweight: bool = False) -> None:
        self._version += 1
        self._stale = self._stale or reweight

    # ---------------------------------------------------------------- prompts
    def tell(self, prompt: str, *, source: str | None = None, authority: int | None = None,
             reliability: float = 1.0) -> PromptRecord:
        """Fuse one plain-language prompt from ``source``.

        ``authority`` (an integer level; default: the source's role in
        :data:`bimnav.fusion.DEFAULT_ROLES`, e.g. foreman 2, else 0) decides whether it may
        lower coefficients below their priors (``relax_authority``); anyone may raise them.
        ``reliability`` in [0, 1] scales its evidence. Asks the backend (the only slow part,
        and the only one outside bimnav), then re-weights the cached field model: no distance
        is computed. Returns the record that :meth:`Plan.explain` shows."""
        if not isinstance(prompt, str) or not prompt.strip():
            raise InvalidParamsError("prompt must be a non-empty string")
        self._check_reliability(reliability)
        with self._lock:
            auth = self._authority(source, authority)
            before = self._room_coefficients()
            ev = self.belief.tell(prompt, backend=self.backend, source=source or "user", reliability=reliability,
                                  authority=auth)
            return self._record(prompt, source, auth, reliability, ev, before)

    def update(self, evidence: dict[str, float], *, source: str | None = None, authority: int | None = None,
               reliability: float = 1.0, rooms: tuple[str, ...] = ()) -> PromptRecord:
        """Fuse evidence given directly as ``{family: e}`` (e in [0, 1], 0.5 neutral),
        optionally for ``rooms`` only; the same authority rule as :meth:`tell`."""
        self._check_reliability(reliability)
        with self._lock:
            auth = self._authority(source, authority)
            before = self._room_coefficients()
            self.belief.update(dict(evidence), reliability=reliability, authority=auth, source=source or "direct",
                               rooms=list(rooms))
            return self._record(DIRECT, source, auth, reliability, {"by_family": evidence, "rooms": rooms}, before)

    @staticmethod
    def _check_reliability(reliability: float) -> None:
        if not (0.0 <= reliability <= 1.0):
            raise InvalidParamsError(f"reliability must be in [0, 1], got {reliability}")

    def _authority(self, source: str | None, authority: int | None) -> int:
        if authority is not None:
            return int(authority)
        return int(self.belief.roles.get((source or "user").lower(), 0))

    def _record(self, prompt: str, source: str | None, authority: int, reliability: float, ev: Any,
                before: dict[tuple[str, str | None], float]) -> PromptRecord:
        after = self._room_coefficients()
        get = ev.get if isinstance(ev, dict) else lambda k, d=None: getattr(ev, k, d)
        rec = PromptRecord(prompt, source, int(authority), float(reliability),
                           {f: float(v) for f, v in dict(get("by_family") or {}).items()},
                           tuple(get("rooms") or ()), get("confidence"),
                           {k: (before.get(k, v), v) for k, v in after.items()})
        self._prompts.append(rec)
        self._bump(reweight=True)
        return rec

    def _new_belief(self) -> Any:
        from .fusion import Belief

        return Belief(dict(self.priors), relax_authority=self.relax_authority,
                      rooms=[name for name, _ in self.scene.rooms], backend=self.backend)

    def reset(self) -> None:
        """Forget every prompt: coefficients go back to the priors. Observed objects stay."""
        with self._lock:
            self.belief = self._new_belief()
            self._prompts.clear()
            self._bump(reweight=True)

    def _add_family(self, family: str) -> None:
        """A family first seen at run time: its prior from the backend, then what the
        prompts told so far say about it (asked again, for this family only)."""
        prior = float(self.backend.prior([family], context=self.context)[family])
        self.priors[family] = prior
        self.belief.add_family(family, prior)
        for rec in self._prompts:
            if rec.prompt == DIRECT:
                continue
            ev = self.backend.evidence(rec.prompt, [family], current={family: prior}, rooms=list(rec.rooms))
            e = ev.by_family.get(family)
            if e is not None and e != 0.5:
                self.belief.update({family: float(e)}, reliability=rec.reliability, authority=rec.authority,
                                   source=rec.source or "user", rooms=list(ev.rooms), prompt=rec.prompt)
        self._stale = True

    # --------------------------------------------------------------- planning
    def plan(self, start: tuple[float, float], goal: tuple[float, float], planner: str = "mha", *,
             snap: float | None = None, max_expansions: int = 0, cancel: Any = None) -> Plan:
        """Plan from ``start`` to ``goal`` (world metres).

        ``planner``: ``"astar"`` the baseline shortest path (the field is ignored, γ = 0);
        ``"mha"`` shared Multi-Heuristic A* on the field cost (the paper's planner; cost
        within w1·w2 of the optimum); ``"risk"`` A* on the field cost ``s·(1 + γ·G)``,
        optimal for it. ``snap`` (metres) moves a blocked start or goal to the nearest
        free cell within that distance. Raises :class:`bimnav.PlanningError` subclasses.
        """
        if planner not in PLANNERS:
            raise InvalidParamsError(f"planner must be one of {', '.join(PLANNERS)}, got {planner!r}")
        with self._lock:
            s = self._snap()
        p = self.params
        t0 = time.perf_counter()
        kwargs: dict[str, Any] = dict(blocked=s.blocked, snap=snap, max_expansions=max_expansions, cancel=cancel)
        if planner == "astar":
            path = self.grid.plan(tuple(start), tuple(goal), planner="astar", gamma=0.0, **kwargs)
        else:
            kwargs.update(field=s.field, gamma=p.gamma, cost=p.cost)
            if planner == "mha":
                kwargs.update(w1=p.w1, w2=p.w2, kappa=p.heuristic_weight)
            path = self.grid.plan(tuple(start), tuple(goal), planner="astar" if planner == "risk" else "mha", **kwargs)
        seconds = time.perf_counter() - t0
        return self._result(path, s, start, goal, planner, seconds)

    def _result(self, path: Any, s: _Snapshot, start: Any, goal: Any, planner: str, seconds: float) -> Plan:
        points = np.asarray(path.points, dtype=float)
        cells = np.asarray(path.cells)
        fps = s.native_footprints
        mdo = float(_grid.clearance(points, fps)) if s.footprints else float("inf")
        s0, g0 = (float(start[0]), float(start[1])), (float(goal[0]), float(goal[1]))
        key = (s0, g0)
        plan = Plan(points, cells, s0, g0, planner, float(path.length), mdo, float(path.cost),
                    float(_grid.field_integral(self.grid, s.field, cells)),
                    tuple(int(e) for e in path.expansions), dict(s.coefficients), dict(s.room_coefficients),
                    dict(self.priors), s.prompts, asdict(self.params), seconds, obstacles=fps)
        with self._lock:
            prev = self._last.get(key)
            self._last[key] = plan.summary()
        return replace(plan, previous=prev) if prev is not None else plan

    def __repr__(self) -> str:
        ny, nx = self.grid.shape
        return (f"Navigator({self.scene.name!r}, {len(self.scene.footprints)} objects, {len(self.priors)} families, "
                f"grid {ny}x{nx} at {self.grid.resolution} m, {len(self._prompts)} prompts, "
                f"{len(self._dynamic.objects)} observed)")
