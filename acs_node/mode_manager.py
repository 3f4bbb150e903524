"""Mode manager: SAFE at start-up, validated ground commands (immediate or time-tagged),
automatic SAFE on FDIR triggers with the reason kept, every command acknowledged.

FDIR authority (docs/faults.md): an FDIR event enters SAFE and cancels every queued time-tagged
command that would leave SAFE (each acknowledged again: "cancelled", with the event); while a fault is
active (`hold`), a command that would leave SAFE is refused when it comes due or arrives, with the
active faults named, and SAFE is re-entered if anything left it."""

from __future__ import annotations

from dataclasses import dataclass

from membrane_sil.commands import MODE_NAMES, SAFE, ModeRequest, validate


@dataclass(frozen=True)
class Ack:
    command_id: int
    accepted: bool
    reason: str
    executed: bool
    mode: int


class ModeManager:
    def __init__(self) -> None:
        self.mode = SAFE
        self.reason = "start-up"
        self.mode_changes = 0
        self.active: ModeRequest | None = None
        self.queue: list[ModeRequest] = []  # time-tagged, sorted by (execute_at_s, command_id)
        self.rejected = 0
        self.fdir_events = 0
        self.last_fdir_event = ""
        self.holding: dict[str, str] = {}  # active faults (monitor -> reason): SAFE is held
        self.refused = 0  # commands refused or cancelled by FDIR

    def _enter(self, mode: int, reason: str, req: ModeRequest | None) -> None:
        if mode != self.mode:
            self.mode_changes += 1
        self.mode, self.reason, self.active = mode, reason, req

    def receive(self, req: ModeRequest, now_s: float) -> list[Ack]:
        """A command arrived. Rejected ones change nothing; accepted ones run now or are queued."""
        reason = validate(req)
        if reason:
            self.rejected += 1
            return [Ack(req.command_id, False, reason, False, self.mode)]
        if req.execute_at_s > now_s:
            self.queue.append(req)
            self.queue.sort(key=lambda r: (r.execute_at_s, r.command_id))
            return [Ack(req.command_id, True, f"queued for t={req.execute_at_s:g} s", False, self.mode)]
        return [self._execute(req)]

    def _execute(self, req: ModeRequest) -> Ack:
        if req.mode != SAFE and self.holding:
            self.refused += 1
            faults = "; ".join(self.holding.values())
            return Ack(
                req.command_id,
                False,
                f"refused: FDIR holds SAFE while a fault is active: {faults}",
                False,
                self.mode,
            )
        self._enter(req.mode, f"ground command {req.command_id}", req)
        return Ack(req.command_id, True, f"executed: {MODE_NAMES[req.mode]}", True, self.mode)

    def due(self, now_s: float) -> list[Ack]:
        """Execute the time-tagged commands whose time has come (call once per control step)."""
        acks = []
        while self.queue and self.queue[0].execute_at_s <= now_s + 1e-9:
            acks.append(self._execute(self.queue.pop(0)))
        return acks

    def fdir(self, event: str, now_s: float) -> list[Ack]:
        """An FDIR trigger: go to SAFE with the reason; cancel the queued commands that would leave it."""
        self.fdir_events += 1
        self.last_fdir_event = event
        if self.mode != SAFE:
            self._enter(SAFE, f"FDIR: {event}", None)
        stale = [r for r in self.queue if r.mode != SAFE]
        self.queue = [r for r in self.queue if r.mode == SAFE]
        self.refused += len(stale)
        why = f"cancelled: FDIR entered SAFE at t={now_s:.1f} s ({event}); queued for t={{:g}} s"
        return [Ack(r.command_id, False, why.format(r.execute_at_s), False, self.mode) for r in stale]

    def hold(self, faults: dict[str, str], now_s: float) -> list[Ack]:
        """The active faults of this step (level): SAFE is held while there are any."""
        self.holding = dict(faults)
        if faults and self.mode != SAFE:
            return self.fdir(f"{next(iter(faults.values()))} (still active)", now_s)
        return []
