"""A lean single-threaded executor: one wait, then every ready entity's callback, called directly.

rclpy's SingleThreadedExecutor rebuilds its wait set through Python generators, wraps each callback in
a Task and wakes itself twice after each one; on these machines that costs about 0.7 ms of CPU per
message (`scripts/iauv bench executor`), which alone would use several cores at the stack's 100 Hz.
This executor waits once on the rcl wait set of every subscription, timer, service, guard condition
and waitable of its nodes, and then handles everything that is ready in that wait, in creation order
(so that, within a node, the messages of one tick are handled in the order their subscriptions were
made). Callbacks run in the spinning thread; coroutine callbacks are not supported (the stack has none).

It uses rclpy's own binding (rclpy.impl.implementation_singleton), as rclpy.wait_for_message does.
"""

from __future__ import annotations

from contextlib import ExitStack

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


class LeanExecutor(Executor):
    def spin_once(self, timeout_sec: float | None = None) -> None:
        nodes = self.get_nodes()
        subscriptions = [s for n in nodes for s in n.subscriptions]
        timers = [t for n in nodes for t in n.timers]
        services = [s for n in nodes for s in n.services]
        waitables = [w for n in nodes for w in n.waitables]
        guards = [g for n in nodes for g in n.guards] + [self._guard, self._sigint_gc]
        with ExitStack() as handles:
            try:
                for entity in (*subscriptions, *timers, *services, *guards):
                    handles.enter_context(entity.handle)
                for waitable in waitables:
                    handles.enter_context(waitable)
            except InvalidHandle:
                return  # an entity is being destroyed: the next call sees the nodes as they are now
            events = sum(w.get_num_entities().num_events for w in waitables)
            counts = [
                len(subscriptions) + sum(w.get_num_entities().num_subscriptions for w in waitables),
                len(guards) + sum(w.get_num_entities().num_guard_conditions for w in waitables),
                len(timers) + sum(w.get_num_entities().num_timers for w in waitables),
                sum(w.get_num_entities().num_clients for w in waitables),
                len(services) + sum(w.get_num_entities().num_services for w in waitables),
            ]
            handles.enter_context(self._context.handle)
            wait_set = _rclpy.WaitSet(*counts, events, self._context.handle)
            wait_set.clear_entities()
            for subscription in subscriptions:
                wait_set.add_subscription(subscription.handle)
            for timer in timers:
                wait_set.add_timer(timer.handle)
            for service in services:
                wait_set.add_service(service.handle)
            for guard in guards:
                wait_set.add_guard_condition(guard.handle)
            for waitable in waitables:
                waitable.add_to_wait_set(wait_set)
            wait_set.wait(timeout_sec_to_nsec(timeout_sec))
            if self._is_shutdown:
                return
            if not self._context.ok():
                raise ExternalShutdownException()
            ready_waitables = [w for w in waitables if w.is_ready(wait_set)]
            ready_timers = set(wait_set.get_ready_entities("timer"))
            ready_subscriptions = set(wait_set.get_ready_entities("subscription"))
            ready_services = set(wait_set.get_ready_entities("service"))
            ready_guards = set(wait_set.get_ready_entities("guard_condition"))
            data = [(w, w.take_data()) for w in ready_waitables]
        for timer in timers:
            if timer.handle.pointer in ready_timers and timer.handle.is_timer_ready():
                timer.handle.call_timer()
                timer.callback()
        for subscription in subscriptions:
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
        for service in services:
            if service.handle.pointer in ready_services:
                request, header = service.handle.service_take_request(service.srv_type.Request)
                if header is not None:
                    service.send_response(service.callback(request, service.srv_type.Response()), header)
        for guard in guards[:-2]:
            if guard.handle.pointer in ready_guards and guard.callback is not None:
                guard.callback()
        for waitable, taken in data:
            _run(waitable.execute(taken))
