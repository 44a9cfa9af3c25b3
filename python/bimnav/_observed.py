"""The navigator's perception API: objects that are not in the BIM model.

:class:`ObservedObjects` is a part of :class:`bimnav.Navigator` (a mixin): it uses the
navigator's lock, field model, occupancy layer and coefficients. Footprints are world metres:
an ``(N, 2)`` ring or a list of rings.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ._dynamic import as_rings
from ._errors import InvalidParamsError
from ._scene import group_name


class ObservedObjects:
    """``observe`` / ``move`` / ``forget``: incremental, on the cells within reach only."""

    _lock: Any
    _dynamic: Any
    _groups: dict[tuple[str, str | None], str]
    _model: Any
    _stale: bool
    _ids: Any
    priors: dict[str, float]
    scene: Any

    if TYPE_CHECKING:  # provided by Navigator
        def _add_family(self, family: str) -> None: ...
        def _apply(self, obj: Any, sign: float) -> None: ...
        def _reblock(self, obj: Any) -> None: ...
        def _bump(self, reweight: bool = False) -> None: ...

    def observe(self, family: str, footprint: Any, id: str | None = None, room: str | None = None) -> str:
        """Add an object seen by perception (not in the BIM). Its distances are computed
        once, within its reach, and its field and occupancy are added on those cells only.
        An unseen ``family`` gets its prior from the backend now, and the prompts told so
        far are applied to it. ``room`` defaults to the room containing the footprint's
        centroid. ``footprint`` is an (N, 2) ring or a list of rings, world metres.
        Returns the object's id."""
        rings = as_rings(footprint)
        with self._lock:
            key = str(id) if id is not None else self._new_id()
            if key in self._dynamic.objects:
                raise InvalidParamsError(f"an observed object with id {key!r} exists; use move() or forget()")
            if family not in self.priors:
                self._add_family(family)
            self._insert(key, family, room if room is not None else self.scene.room_of(rings), rings)
            self._bump()
            return key

    def move(self, id: str, footprint: Any) -> None:
        """Replace an observed object's footprint (world metres); its family stays, and its
        room follows the footprint unless it was given explicitly."""
        rings = as_rings(footprint)
        with self._lock:
            old = self._get(id)
            auto = old.room == self.scene.room_of(list(old.rings))
            self._delete(id)
            self._insert(id, old.family, self.scene.room_of(rings) if auto else old.room, rings)
            self._bump()

    def forget(self, id: str) -> None:
        """Remove an observed object: its field and occupancy go, on its cells only."""
        with self._lock:
            self._get(id)
            self._delete(id)
            self._bump()

    @property
    def observed(self) -> dict[str, str]:
        """``{id: family}`` of the observed objects."""
        with self._lock:
            return {k: o.family for k, o in self._dynamic.objects.items()}

    def _new_id(self) -> str:
        while True:
            key = f"obs{next(self._ids)}"
            if key not in self._dynamic.objects:
                return key

    def _get(self, id: str) -> Any:
        try:
            return self._dynamic.objects[id]
        except KeyError:
            raise InvalidParamsError(f"no observed object with id {id!r}; observed: {sorted(self._dynamic.objects)}") from None

    def _insert(self, key: str, family: str, room: str | None, rings: list[np.ndarray]) -> None:
        pair = (family, room)
        new_group = pair not in self._groups
        group = self._groups.setdefault(pair, group_name(family, room))
        obj = self._dynamic.add(key, family, room, group, rings, self._model)
        if new_group:
            self._stale = True  # a new (family, room) pair: its coefficient is not cached yet
        self._apply(obj, +1.0)
        self._reblock(obj)

    def _delete(self, key: str) -> None:
        obj = self._dynamic.objects[key]
        self._apply(obj, -1.0)  # before the model forgets its distances
        self._dynamic.remove(key, self._model)
        self._reblock(obj)
