"""Signing through the endpoint on real loopback sockets: pymavlink clients, raw forged frames."""

from __future__ import annotations

import socket
import stat
from collections.abc import Iterator

import pytest
from mavlink_harness import Harness, loopback_links, recv, wait_until
from pymavlink import mavutil

from fcsitl.mavlink.signing import SigningMode, SigningState
from fcsitl.mavlink.signing_keys import FILE_MODE, KeyStore

from .signing_helpers import KEY, OTHER_KEY, M, command_long, heartbeat_v1, signer

ARM = M.MAV_CMD_COMPONENT_ARM_DISARM


def _harness(tmp_path, mode: SigningMode, key: bytes | None) -> Harness:
    return Harness(tmp_path, loopback_links(), signing=SigningState(mode, key),
                   key_store=KeyStore(tmp_path / "keys" / "mavlink_signing.key"))


@pytest.fixture
def required(tmp_path) -> Iterator[Harness]:
    h = _harness(tmp_path, SigningMode.REQUIRED, KEY)
    yield h
    h.close()


@pytest.fixture
def optional(tmp_path) -> Iterator[Harness]:
    h = _harness(tmp_path, SigningMode.OPTIONAL, None)
    yield h
    h.close()


def _counter(h: Harness, name: str) -> int:
    return h.endpoint.counters()["gcs"][name]


def _raw(h: Harness, *frames: bytes) -> None:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        for frame in frames:
            s.sendto(frame, ("127.0.0.1", h.port()))


def _signed_client(h: Harness, key: bytes) -> mavutil.mavfile:
    conn = h.client()
    conn.setup_signing(key, sign_outgoing=True)
    return conn


def test_unsigned_command_is_dropped_when_required_and_signed_one_is_acked(required):
    unsigned = required.client()  # its HEARTBEAT is allow-listed: the vehicle answered it
    unsigned.mav.command_long_send(1, 1, ARM, 0, 1, 0, 0, 0, 0, 0, 0)
    assert wait_until(lambda: _counter(required, "rx_sign_unsigned") == 1)
    assert required.vehicle.calls == []
    signed = _signed_client(required, KEY)
    signed.mav.command_long_send(1, 1, ARM, 0, 1, 0, 0, 0, 0, 0, 0)
    ack = recv(signed, "COMMAND_ACK", command=ARM)
    assert ack is not None and ack.result == M.MAV_RESULT_ACCEPTED and ack.get_signed()
    assert required.vehicle.calls == [("arm", False)]


def test_mavlink1_is_dropped_when_required(required):
    v1_command = M.MAVLink_command_long_message(1, 1, ARM, 0, 1, 0, 0, 0, 0, 0, 0).pack(
        signer(None), force_mavlink1=True)
    _raw(required, heartbeat_v1(), v1_command)
    assert wait_until(lambda: _counter(required, "rx_sign_v1_dropped") == 2)
    assert required.vehicle.calls == [] and _counter(required, "rx_messages") == 0


def test_a_replayed_signed_frame_is_rejected(required):
    frame = command_long(signer(KEY), ARM, 1)
    _raw(required, frame, frame, frame)
    assert wait_until(lambda: _counter(required, "rx_sign_replay") == 2)
    assert _counter(required, "rx_messages") == 1 and required.vehicle.calls == [("arm", False)]


def test_a_forged_frame_with_a_huge_timestamp_does_not_lock_out_the_genuine_client(required):
    genuine = _signed_client(required, KEY)  # sysid 255, compid 190, link_id 0 like the forgery
    forged = command_long(signer(OTHER_KEY, timestamp=2**48 - 2), ARM, 0)
    _raw(required, forged)
    assert wait_until(lambda: _counter(required, "rx_sign_bad_signature") == 1)
    genuine.mav.command_long_send(1, 1, ARM, 0, 1, 0, 0, 0, 0, 0, 0)
    ack = recv(genuine, "COMMAND_ACK", command=ARM)
    assert ack is not None and ack.result == M.MAV_RESULT_ACCEPTED
    assert required.vehicle.calls == [("arm", False)]


def test_setup_signing_is_refused_while_armed(optional, tmp_path):
    optional.vehicle.snap = optional.vehicle.snap._replace(armed=True)
    c = optional.client()
    c.mav.setup_signing_send(1, 1, list(KEY), 0)
    text = recv(c, "STATUSTEXT", text="Signing setup refused: refused while armed")
    assert text is not None and optional.endpoint.signing.key is None
    assert not (tmp_path / "keys").exists()


def test_setup_signing_sets_persists_and_clears_the_key(tmp_path):
    optional = _harness(tmp_path, SigningMode.OPTIONAL, None)
    try:
        _set_persist_clear(optional, tmp_path / "keys" / "mavlink_signing.key")
    finally:
        optional.close()
    tlog = optional.tlog_path.read_bytes()  # closed: everything flushed
    assert KEY not in tlog and OTHER_KEY not in tlog


def _set_persist_clear(optional: Harness, store_path) -> None:
    c = optional.client()
    c.mav.setup_signing_send(1, 1, list(KEY), 0)
    assert recv(c, "STATUSTEXT", text="Signing key set") is not None
    assert optional.endpoint.signing.key == KEY
    assert stat.S_IMODE(store_path.stat().st_mode) == FILE_MODE
    assert KeyStore(store_path).load()[0] == KEY

    intruder = optional.client(sysid=200)  # unsigned: cannot replace the active key
    intruder.mav.setup_signing_send(1, 1, list(OTHER_KEY), 0)
    assert wait_until(lambda: _counter(optional, "rx_rejected") == 1)
    assert optional.endpoint.signing.key == KEY

    owner = _signed_client(optional, KEY)
    assert recv(owner, "HEARTBEAT", timeout_s=2.0).get_signed()  # outgoing frames are signed
    owner.mav.setup_signing_send(1, 1, [0] * 32, 0)
    assert wait_until(lambda: optional.endpoint.signing.key is None)
    assert not store_path.exists()
