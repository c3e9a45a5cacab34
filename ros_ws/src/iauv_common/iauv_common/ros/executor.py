"""A lean single-threaded executor: one wait, then every ready entity's callback, called directly.

rclpy's SingleThreadedExecutor rebuilds its wait set through Python generators, wraps each callback in
a Task and wakes itself twice after each one: with the recorder's 37 subscriptions it spends about
260 us of CPU per message, this executor about 90 us (`scripts/iauv bench executor`, each message its
own wake-up).
This executor waits on one rcl wait set holding every subscription, timer, service, guard condition
and waitable of its nodes, and then handles everything that is ready in that wait, in creation order
(so that, within a node, the messages of one tick are handled in the order their subscriptions were
made); where the process shares readers (iauv_common.ros.shared_subscriptions), it takes every ready
message first and then calls every callback they go to in the order of their subscriptions, as if each
had a reader of its own. Callbacks run in the spinning thread; coroutine callbacks are not supported
(the stack has none).

The wait set, the entity lists, their handles and the in-use marks on them are kept from one wait to
the next and looked at again only after the executor was woken: rclpy wakes it whenever a node or an
entity is added or destroyed, and a wait that finds the wake-up rebuilds (if anything changed) and
takes what is ready with the new entities. A handle whose destruction is requested meanwhile is
destroyed when the executor lets it go, at the next rebuild or at shutdown.

QoS events (an incompatible QoS offered, say: iauv_common.ros.lean_node gives each subscription one
handler) only ever lead to a warning, so they are waited on at most every EVENT_POLL_PERIOD, not at
every wait: an event stays pending until taken, and a wait that leaves them out returns by their next
poll at the latest (and no wait lasts longer than that, so that a signal reaches the main thread).
Adding and checking one handler per subscription at every wait cost about 70 us a
wait with 37 subscriptions (190 us of CPU per message instead of 120, same benchmark); the recorder
waits 12 times a tick.

Work that nothing in the process waits for (a controller's state, a reference, /tf) can be handed to
`defer`: it runs once a wait finds nothing else ready, or before the next wait once it has waited
DEFERRAL_LIMIT. In a container that puts the commands of every node of a tick before the outputs only
a recorder or a viewer reads, so that the simulator steps while those are built and published
(docs/architecture.md, "Off the critical path").

It uses rclpy's own binding (rclpy.impl.implementation_singleton), as rclpy.wait_for_message does.
"""

from __future__ import annotations

import threading
import time
from collections import deque
from collections.abc import Callable
from contextlib import ExitStack
from dataclasses import dataclass, field

from rclpy.event_handler import EventHandler
from rclpy.exceptions import InvalidHandle
from rclpy.executors import Executor, ExternalShutdownException
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.subscription import Subscription
from rclpy.utilities import timeout_sec_to_nsec

from iauv_common.ros import shared_subscriptions

EVENT_POLL_PERIOD = 0.5  # s, steady: how often the QoS event handlers are waited on
DEFERRAL_LIMIT = 0.005  # s, steady: deferred work runs before the next wait once it has waited this long


def _take(subscription: Subscription) -> tuple | None:
    """The subscription's next message and its info, or None."""
    try:
        return subscription.handle.take_message(subscription.msg_type, subscription.raw)
    except RuntimeError as error:
        raise RuntimeError(f"{subscription.topic_name}: {error}") from error


def _run(result: object) -> None:
    """Drive a coroutine returned by a waitable's execute() to its end (they never await anything)."""
    if hasattr(result, "send"):
        try:
            while True:
                result.send(None)
        except StopIteration:
            pass


@dataclass
class _Entities:
    """The entities of the executor's nodes as of one rebuild, held in use, and their wait set."""

    key: tuple[int, ...]
    subscriptions: list
    timers: list
    services: list
    guards: list
    events: list  # QoS event handlers
    waitables: list  # every other waitable
    wait_set: object = None
    holds: ExitStack = field(default_factory=ExitStack)
    # the handles to add to each wait, and each ready handle's entity (by the handle's pointer)
    subscription_handles: list = field(default_factory=list)
    timer_handles: list = field(default_factory=list)
    service_handles: list = field(default_factory=list)
    guard_handles: list = field(default_factory=list)
    subscription_of: dict = field(default_factory=dict)
    timer_of: dict = field(default_factory=dict)
    service_of: dict = field(default_factory=dict)
    guard_of: dict = field(default_factory=dict)  # the nodes' guard conditions that have a callback
    # where the process shares readers: each subscription's callbacks (shared_subscriptions.Subscriber)
    subscribers_of: dict | None = None

    def index(self, node_guards: list) -> None:
        self.subscription_handles = [s.handle for s in self.subscriptions]
        self.timer_handles = [t.handle for t in self.timers]
        self.service_handles = [s.handle for s in self.services]
        self.guard_handles = [g.handle for g in self.guards]
        self.subscription_of = {s.handle.pointer: s for s in self.subscriptions}
        self.timer_of = {t.handle.pointer: t for t in self.timers}
        self.service_of = {s.handle.pointer: s for s in self.services}
        self.guard_of = {g.handle.pointer: g for g in node_guards if g.callback is not None}
        sharing = shared_subscriptions.active()
        if sharing is not None and sharing.readers:
            self.subscribers_of = {s.handle.pointer: sharing.subscribers(s) for s in self.subscriptions}


class LeanExecutor(Executor):
    def __init__(self, *args: object, **kwargs: object) -> None:
        super().__init__(*args, **kwargs)
        self._entities: _Entities | None = None
        self._spinning = threading.Lock()  # held by the thread inside spin_once
        self._next_event_poll = 0.0  # time.monotonic() at which the QoS events are next waited on
        self._stale = True  # the entities may have changed since the last rebuild
        self._deferred: deque[Callable[[], None]] = deque()
        self._deferred_since = 0.0  # time.monotonic() at which the oldest deferred work was handed over

    def defer(self, work: Callable[[], None]) -> None:
        """Run `work` in the spinning thread once a wait finds nothing else ready, or before the next
        wait once it has waited DEFERRAL_LIMIT (module docstring); deferred work runs in the order given."""
        if not self._deferred:
            self._deferred_since = time.monotonic()
        self._deferred.append(work)

    def run_deferred(self) -> None:
        """Run every deferred work now (also what a deferred work defers)."""
        while self._deferred:
            self._deferred.popleft()()

    def _gather(self) -> tuple[tuple[int, ...], list, list, list, list, list]:
        nodes = self.get_nodes()
        subscriptions = [s for n in nodes for s in n.subscriptions]
        timers = [t for n in nodes for t in n.timers]
        services = [s for n in nodes for s in n.services]
        waitables = [w for n in nodes for w in n.waitables]
        guards = [g for n in nodes for g in n.guards] + [self._guard, self._sigint_gc]
        key = tuple(map(id, (*subscriptions, *timers, *services, *waitables, *guards)))
        return key, subscriptions, timers, services, guards, waitables

    def _release(self) -> None:
        if self._entities is not None:
            self._entities.holds.close()
            self._entities = None

    def _rebuild(self) -> _Entities | None:
        """The current entities, in use, with a wait set sized for them (None if one is being destroyed)."""
        if self._entities is not None and not self._stale:
            return self._entities
        key, subscriptions, timers, services, guards, waitables = self._gather()
        if self._entities is not None and self._entities.key == key:
            self._stale = False
            return self._entities
        self._release()
        events = [w for w in waitables if isinstance(w, EventHandler)]
        others = [w for w in waitables if not isinstance(w, EventHandler)]
        entities = _Entities(key, subscriptions, timers, services, guards, events, others)
        try:
            for entity in (*subscriptions, *timers, *services, *guards):
                entities.holds.enter_context(entity.handle)
            for waitable in waitables:
                entities.holds.enter_context(waitable)
            entities.holds.enter_context(self._context.handle)
        except InvalidHandle:
            entities.holds.close()
            return None  # an entity is being destroyed: the next call sees the nodes as they are now
        counts = [w.get_num_entities() for w in others]
        entities.wait_set = _rclpy.WaitSet(
            len(subscriptions) + sum(c.num_subscriptions for c in counts),
            len(guards) + sum(c.num_guard_conditions for c in counts),
            len(timers) + sum(c.num_timers for c in counts),
            sum(c.num_clients for c in counts),
            len(services) + sum(c.num_services for c in counts),
            len(events) + sum(c.num_events for c in counts),
            self._context.handle,
        )
        entities.index(guards[:-2])
        self._entities = entities
        self._stale = False
        return entities

    def shutdown(self, timeout_sec: float | None = None) -> bool:
        """Wake the spinning thread, wait until it has left its wait, then destroy what it waited on.

        rclpy's own shutdown destroys the executor's guard conditions at once; letting go of the
        entities while another thread is still inside rcl_wait on them would free memory under it.
        """
        with self._shutdown_lock:
            if not self._is_shutdown:
                self._is_shutdown = True
                self._guard.trigger()
        if not self._spinning.acquire(timeout=-1 if timeout_sec is None else timeout_sec):
            return False
        try:
            done = super().shutdown(timeout_sec)
            self._release()
        finally:
            self._spinning.release()
        return done

    def spin_once(self, timeout_sec: float | None = None) -> None:
        with self._spinning:
            if not self._is_shutdown:
                self._spin_once(timeout_sec)

    def _spin_once(self, timeout_sec: float | None) -> None:
        if self._deferred:
            if time.monotonic() - self._deferred_since < DEFERRAL_LIMIT and self._wait_and_handle(0):
                return  # what was ready comes first; the deferred work waits for a wait that finds nothing
            self.run_deferred()
        self._wait_and_handle(timeout_sec)

    def _wait_and_handle(self, timeout_sec: float | None) -> bool:
        """One wait, then every ready entity's callback; whether anything was ready."""
        e = self._rebuild()
        if e is None:
            return False
        wait_set = e.wait_set
        wait_set.clear_entities()
        add = wait_set.add_subscription
        for handle in e.subscription_handles:
            add(handle)
        for handle in e.timer_handles:
            wait_set.add_timer(handle)
        for handle in e.service_handles:
            wait_set.add_service(handle)
        for handle in e.guard_handles:
            wait_set.add_guard_condition(handle)
        now = time.monotonic()
        events = e.events if now >= self._next_event_poll else ()
        if events:
            self._next_event_poll = now + EVENT_POLL_PERIOD
        # No wait outlasts a poll period, events or not: Python runs a signal's handler only once the
        # wait has returned (iauv_common.ros.spinning.init_node_process).
        bound = self._next_event_poll - now if e.events and not events else EVENT_POLL_PERIOD
        timeout_sec = bound if timeout_sec is None or timeout_sec < 0 else min(timeout_sec, bound)
        for waitable in (*events, *e.waitables):
            waitable.add_to_wait_set(wait_set)
        wait_set.wait(timeout_sec_to_nsec(timeout_sec))
        if self._is_shutdown:
            self._release()
            return False
        if not self._context.ok():
            self._release()
            raise ExternalShutdownException()
        ready_guards = wait_set.get_ready_entities("guard_condition")
        for pointer in ready_guards:  # a guard condition's trigger is used up by the wait that sees it
            guard = e.guard_of.get(pointer)
            if guard is not None:
                guard.callback()
        if self._guard.handle.pointer in ready_guards:
            # rclpy wakes its executor when an entity or a node is added or destroyed: rebuild, and take
            # what is ready then (what this wait found is still ready: data stays queued until taken)
            self._stale = True
            if timeout_sec != 0:
                self._wait_and_handle(0)
            return True
        ready_waitables = [w for w in (*events, *e.waitables) if w.is_ready(wait_set)]
        data = [(w, w.take_data()) for w in ready_waitables]
        ready_timers = wait_set.get_ready_entities("timer")
        ready_subscriptions = wait_set.get_ready_entities("subscription")
        ready_services = wait_set.get_ready_entities("service")
        for pointer in ready_timers:  # in the order added: creation order
            timer = e.timer_of[pointer]
            if timer.handle.is_timer_ready():
                timer.handle.call_timer()
                timer.callback()
        if e.subscribers_of is None:
            for pointer in ready_subscriptions:
                subscription = e.subscription_of[pointer]
                taken = _take(subscription)
                if taken is not None:
                    if subscription._callback_type is Subscription.CallbackType.MessageOnly:
                        subscription.callback(taken[0])
                    else:
                        subscription.callback(*taken)
        else:  # shared readers: every callback of the messages taken, in the order of their subscriptions
            calls = []
            for pointer in ready_subscriptions:
                taken = _take(e.subscription_of[pointer])
                if taken is not None:
                    calls += ((s, taken) for s in e.subscribers_of[pointer])
            calls.sort(key=lambda call: call[0].sequence)
            for subscriber, taken in calls:
                if subscriber.with_info:
                    subscriber.callback(*taken)
                else:
                    subscriber.callback(taken[0])
        for pointer in ready_services:
            service = e.service_of[pointer]
            request, header = service.handle.service_take_request(service.srv_type.Request)
            if header is not None:
                service.send_response(service.callback(request, service.srv_type.Response()), header)
        for waitable, taken in data:
            _run(waitable.execute(taken))
        return bool(ready_guards or data or ready_timers or ready_subscriptions or ready_services)
