"""Event-gated position streams: sent on motion beyond the threshold or after the keepalive."""

from __future__ import annotations


from pymavlink.dialects.v20 import common as mavlink

from fcsitl.mavlink.event_streams import EventGate, EventStreamConfig
from mavlink_harness import make_snapshot

LOCAL = mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED
ATTITUDE = mavlink.MAVLINK_MSG_ID_ATTITUDE


def test_gate_sends_first_then_only_on_motion_or_keepalive():
    gate = EventGate(EventStreamConfig(position_threshold_m=0.1, velocity_threshold_m_s=0.1, keepalive_s=1.0))
    still = make_snapshot(position_ned_m=(0.0, 0.0, -5.0), velocity_ned_m_s=(0.0, 0.0, 0.0))
    assert gate.allow(LOCAL, still, 0.0)
    assert not gate.allow(LOCAL, still, 0.02)
    assert not gate.allow(LOCAL, still._replace(position_ned_m=(0.09, 0.0, -5.0)), 0.04)
    assert gate.allow(LOCAL, still._replace(position_ned_m=(0.0, -0.1, -5.0)), 0.06)
    assert not gate.allow(LOCAL, still._replace(position_ned_m=(0.0, -0.1, -5.0)), 0.08)
    assert gate.allow(LOCAL, still._replace(position_ned_m=(0.0, -0.1, -5.0),
                                     velocity_ned_m_s=(0.0, 0.0, 0.2)), 0.10)
    assert not gate.allow(LOCAL, still._replace(position_ned_m=(0.0, -0.1, -5.0),
                                         velocity_ned_m_s=(0.0, 0.0, 0.2)), 1.0)
    assert gate.allow(LOCAL, still._replace(position_ned_m=(0.0, -0.1, -5.0),
                                     velocity_ned_m_s=(0.0, 0.0, 0.2)), 1.10)  # keepalive
    assert (gate.sent, gate.suppressed) == (4, 4)


def test_other_streams_are_never_gated():
    gate = EventGate(EventStreamConfig())
    snap = make_snapshot()
    assert all(gate.allow(ATTITUDE, snap, 0.01 * k) for k in range(10))
    assert gate.suppressed == 0
