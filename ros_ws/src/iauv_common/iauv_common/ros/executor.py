"""A lean single-threaded executor: one wait, then every ready entity's callback, called directly.

rclpy's SingleThreadedExecutor rebuilds its wait set through Python generators, wraps each callback in
a Task and wakes itself twice after each one; on these machines that costs about 0.7 ms of CPU per
message (`scripts/iauv bench executor`), which alone would use several cores at the stack's 100 Hz.
This executor waits on one rcl wait set holding every subscription, timer, service, guard condition
and waitable of its nodes, and then handles everything that is ready in that wait, in creation order
(so that, within a node, the messages of one tick are handled in the order their subscriptions were
made). Callbacks run in the spinning thread; coroutine callbacks are not supported (the stack has none).

The wait set, the entity lists and the in-use marks on the entities' handles are kept from one wait
to the next and rebuilt only when the entities change (a node or an entity added or destroyed: rclpy
wakes the executor then). A handle whose destruction is requested meanwhile is destroyed when the
executor lets it go, at the next rebuild or at shutdown. The QoS event handlers rclpy gives every
publisher and subscription are asked whether they are ready only when some event is.

It uses rclpy's own binding (rclpy.impl.implementation_singleton), as rclpy.wait_for_message does.
"""

from __future__ import annotations

import threading
from contextlib import ExitStack
from dataclasses import dataclass, field

from rclpy.event_handler import EventHandler
from rclpy.exceptions import InvalidHandle
from rclpy.executors import Executor, ExternalShutdownException
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.subscription import Subscription
from rclpy.utilities import timeout_sec_to_nsec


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


class LeanExecutor(Executor):
    def __init__(self, *args: object, **kwargs: object) -> None:
        super().__init__(*args, **kwargs)
        self._entities: _Entities | None = None
        self._spinning = threading.Lock()  # held by the thread inside spin_once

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
        key, subscriptions, timers, services, guards, waitables = self._gather()
        if self._entities is not None and self._entities.key == key:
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
        self._entities = entities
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
        e = self._rebuild()
        if e is None:
            return
        wait_set = e.wait_set
        wait_set.clear_entities()
        for subscription in e.subscriptions:
            wait_set.add_subscription(subscription.handle)
        for timer in e.timers:
            wait_set.add_timer(timer.handle)
        for service in e.services:
            wait_set.add_service(service.handle)
        for guard in e.guards:
            wait_set.add_guard_condition(guard.handle)
        for waitable in (*e.events, *e.waitables):
            waitable.add_to_wait_set(wait_set)
        wait_set.wait(timeout_sec_to_nsec(timeout_sec))
        if self._is_shutdown:
            self._release()
            return
        if not self._context.ok():
            self._release()
            raise ExternalShutdownException()
        ready_waitables = [w for w in (*e.events, *e.waitables) if w.is_ready(wait_set)]
        ready_timers = set(wait_set.get_ready_entities("timer"))
        ready_subscriptions = set(wait_set.get_ready_entities("subscription"))
        ready_services = set(wait_set.get_ready_entities("service"))
        ready_guards = set(wait_set.get_ready_entities("guard_condition"))
        data = [(w, w.take_data()) for w in ready_waitables]
        for timer in e.timers:
            if timer.handle.pointer in ready_timers and timer.handle.is_timer_ready():
                timer.handle.call_timer()
                timer.callback()
        for subscription in e.subscriptions:
            if subscription.handle.pointer in ready_subscriptions:
                try:
                    taken = subscription.handle.take_message(subscription.msg_type, subscription.raw)
                except RuntimeError as error:
                    raise RuntimeError(f"{subscription.topic_name}: {error}") from error
                if taken is not None:
                    if subscription._callback_type is Subscription.CallbackType.MessageOnly:
                        subscription.callback(taken[0])
                    else:
                        subscription.callback(*taken)
        for service in e.services:
            if service.handle.pointer in ready_services:
                request, header = service.handle.service_take_request(service.srv_type.Request)
                if header is not None:
                    service.send_response(service.callback(request, service.srv_type.Response()), header)
        for guard in e.guards[:-2]:
            if guard.handle.pointer in ready_guards and guard.callback is not None:
                guard.callback()
        for waitable, taken in data:
            _run(waitable.execute(taken))
