"""Which tick a node answers and when (iauv_common.tick_sync): same-tick and previous-tick inputs,
announced camera frames, newer ticks making older ones moot, restarts."""

from __future__ import annotations

from iauv_common.tick_sync import StampedBuffer, TickSynchronizer

MS = 1_000_000
T0, T1, T2 = 0, 10 * MS, 20 * MS


def test_a_tick_waits_for_its_own_navigation_estimate_and_the_previous_ticks_phase() -> None:
    sync = TickSynchronizer(same_tick=["navigation"], previous_tick=["phase"])
    assert sync.ready() is None and sync.missing() == ["joint_states"]
    assert sync.start_tick(T0)
    assert sync.missing() == ["navigation"]  # tick 0 has no previous tick: no phase to wait for
    sync.note("navigation", T0)
    assert sync.ready() == T0
    sync.answer(T0)
    assert sync.ready() is None  # answered once
    sync.start_tick(T1)
    sync.note("navigation", T1)
    assert sync.missing() == ["phase"]  # the phase of tick 0
    sync.note("phase", T0)
    assert sync.ready() == T1


def test_an_estimate_of_an_older_tick_does_not_answer_the_newer_one() -> None:
    sync = TickSynchronizer(same_tick=["navigation"])
    sync.start_tick(T1)
    sync.note("navigation", T0)
    assert sync.ready() is None
    sync.note("navigation", T2)  # newer than the tick: the tick's estimate was skipped, the tick can go
    assert sync.ready() == T1


def test_an_announced_frame_holds_the_ticks_after_it_until_its_perception_is_in() -> None:
    sync = TickSynchronizer(frames=True)
    sync.start_tick(T0)
    sync.announce(T0)
    assert sync.ready() == T0  # the frame of tick 0 is used from the tick after it
    sync.answer(T0)
    sync.start_tick(T1)
    assert sync.ready() is None and sync.missing() == ["perception of the frame at 0.000 s"]
    sync.frame_done(T0)
    assert sync.ready() == T1


def test_a_frame_done_before_its_announcement_is_not_waited_for() -> None:
    sync = TickSynchronizer(frames=True)
    sync.frame_done(T0)
    sync.announce(T0)
    sync.start_tick(T1)
    assert sync.ready() == T1


def test_a_newer_tick_makes_an_unanswered_one_moot_and_an_older_one_is_ignored() -> None:
    sync = TickSynchronizer(same_tick=["navigation"])
    sync.start_tick(T0)
    assert sync.pending() == T0
    assert sync.start_tick(T1)
    assert sync.pending() == T1
    assert not sync.start_tick(T0) and not sync.start_tick(T1)
    sync.note("navigation", T1)
    assert sync.ready() == T1


def test_reset_forgets_every_tick_and_input() -> None:
    sync = TickSynchronizer(same_tick=["navigation"], frames=True)
    sync.start_tick(T2)
    sync.note("navigation", T2)
    sync.announce(T1)
    sync.reset()
    assert sync.start_tick(T0)  # time went back: accepted after the reset
    assert sync.missing() == ["navigation"]


def test_a_stamped_buffer_gives_the_newest_value_at_or_before_a_stamp_and_prunes_behind_a_horizon() -> None:
    buffer: StampedBuffer[str] = StampedBuffer()
    for stamp, value in ((T2, "c"), (T0, "a"), (T1, "b")):
        buffer.add(stamp, value)
    assert buffer.at(T1) == "b" and buffer.at(T1 + 1) is None
    assert buffer.latest_at_or_before(T1 + 5 * MS) == (T1, "b")
    assert buffer.latest_at_or_before(T0 - 1) is None
    buffer.prune(T1)
    assert len(buffer) == 2 and buffer.at(T0) is None and buffer.stamps() == [T1, T2]


def test_after_a_restart_a_buffer_keeps_only_what_the_new_session_can_have_sent() -> None:
    buffer: StampedBuffer[str] = StampedBuffer()
    for stamp in (T0, T1, T2):
        buffer.add(stamp, "x")
    buffer.keep_through(T1)  # time went back to T1: later stamps are the old session's
    assert buffer.stamps() == [T0, T1]
    buffer.keep_through(None)  # a new session announced itself: nothing is kept
    assert len(buffer) == 0


def test_a_stamped_buffer_stays_in_stamp_order_whatever_the_arrival_order() -> None:
    buffer: StampedBuffer[int] = StampedBuffer()
    for stamp in (5, 1, 9, 3, 3, 7):
        buffer.add(stamp, stamp * 10)
    assert buffer.stamps() == [1, 3, 5, 7, 9] and buffer.at(3) == 30
    assert buffer.latest_at_or_before(6) == (5, 50) and buffer.latest_at_or_before(100) == (9, 90)
    buffer.prune(4)
    assert buffer.stamps() == [5, 7, 9] and buffer.at(3) is None


def test_a_tick_waits_for_a_sensor_sample_stamped_within_its_period_even_if_it_lags_the_tick() -> None:
    sync = TickSynchronizer(tick_period=["imu"])
    sync.start_tick(T0)
    assert sync.missing() == ["imu"]
    sync.note("imu", T0)
    assert sync.ready() == T0
    sync.answer(T0)
    sync.start_tick(T1)
    assert sync.missing() == ["imu"]  # the sample of tick 0 is not this tick's
    sync.note("imu", T1 - 2 * MS)  # stamped 2 ms before the tick (a sensor with its own clock)
    assert sync.ready() == T1


def test_a_frame_whose_image_the_pose_estimator_never_got_is_not_waited_for_once_a_newer_one_is_done() -> None:
    """Issue 17's SIGSTOP of the pose estimator: the images of a stopped reader are lost; the lockstep
    must not wait for their results for ever."""
    sync = TickSynchronizer(frames=True)
    sync.start_tick(T0)
    sync.announce(T0)
    sync.answer(T0)
    sync.announce(T1)
    sync.start_tick(T2)
    assert sync.missing() == ["perception of the frame at 0.000 s", "perception of the frame at 0.010 s"]
    sync.frame_done(T1)  # frame 0's image never reached the pose estimator
    assert sync.ready() == T2


def test_frames_given_up_on_are_those_announced_before_the_newest_tick_and_a_late_result_still_counts() -> None:
    """When no newer frame comes (the simulator waits for the stack, the stack for the lost frame's
    result), the node gives the frames up after frame_patience (iauv_common.ros.ticked_node)."""
    sync = TickSynchronizer(frames=True)
    sync.start_tick(T0)
    sync.announce(T0)
    sync.answer(T0)
    sync.start_tick(T1)
    sync.announce(T1)  # the frame of the newest tick is not due yet
    assert sync.give_up_frames() == [T0]
    assert sync.ready() == T1 and sync.give_up_frames() == []
    sync.answer(T1)
    sync.frame_done(T0)  # a result that comes after all
    sync.start_tick(T2)
    assert sync.missing() == ["perception of the frame at 0.010 s"]


def test_the_nearest_value_to_a_stamp_between_ticks_is_found_within_a_bound() -> None:
    buffer: StampedBuffer[str] = StampedBuffer()
    buffer.add(T0, "tick 0")
    buffer.add(T1, "tick 1")
    assert buffer.nearest(T1 - 4 * MS, within=20 * MS) == (T1, "tick 1")  # a frame stamped 4 ms early
    assert buffer.nearest(T0 + 5 * MS, within=20 * MS) == (T0, "tick 0")  # halfway: the earlier
    assert buffer.nearest(T1 + 30 * MS, within=20 * MS) is None
