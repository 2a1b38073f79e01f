"""MAVLink 2 signing rules, frame by frame through `framing.decode_datagram` (no sockets)."""

from __future__ import annotations

import stat

import pytest
from pymavlink.dialects.v20 import common as mavlink

from fcsitl.mavlink.counters import LinkCounters
from fcsitl.mavlink.framing import decode_datagram
from fcsitl.mavlink.signing import (
    NEW_STREAM_MAX_AGE,
    SigningMode,
    SigningState,
    timestamp_from_unix,
)
from fcsitl.mavlink.signing_keys import (
    FILE_MODE,
    KeyStore,
    SigningKeyError,
    initial_signing_state,
    read_key_file,
)

from .signing_helpers import KEY, OTHER_KEY, M, heartbeat_v1, ping, signer

NOW_UNIX_S = 1_700_000_000.0
NOW = timestamp_from_unix(NOW_UNIX_S)


def state(mode: SigningMode, key: bytes | None = KEY) -> SigningState:
    return SigningState(mode, key, unix_clock=lambda: NOW_UNIX_S)


def receive(signing: SigningState, *frames: bytes) -> tuple[list, LinkCounters]:
    """Each frame in its own datagram; returns the decoded messages and the counters."""
    counters = LinkCounters()
    out = []
    for frame in frames:
        out += [m for m, _ in decode_datagram(frame, mavlink.MAVLink(None), counters, 16, signing)]
    return out, counters


def test_without_a_key_everything_is_accepted_even_when_required():
    frames = (ping(signer(None)), ping(signer(OTHER_KEY, timestamp=NOW)), heartbeat_v1())
    for mode in SigningMode:
        messages, _ = receive(state(mode, key=None), *frames)
        assert len(messages) == 3 and not any(m.get_signed() for m in messages)


def test_optional_accepts_unsigned_and_verifies_signed():
    messages, counters = receive(state(SigningMode.OPTIONAL), ping(signer(None)),
                                 ping(signer(KEY, timestamp=NOW)), heartbeat_v1())
    assert [m.get_signed() for m in messages] == [False, True, False]
    assert counters.rx_signed_ok == 1


@pytest.mark.parametrize("mode", [SigningMode.OPTIONAL, SigningMode.REQUIRED])
def test_a_bad_signature_is_rejected_in_every_mode(mode):
    messages, counters = receive(state(mode), ping(signer(OTHER_KEY, timestamp=NOW)))
    assert messages == [] and counters.rx_sign_bad_signature == 1


@pytest.mark.parametrize(
    "message, allowed",
    [
        (M.MAVLink_heartbeat_message(6, 8, 0, 0, 0, 3), True),
        (M.MAVLink_radio_status_message(1, 2, 3, 4, 5, 6, 7), True),
        (M.MAVLink_adsb_vehicle_message(1, 2, 3, 0, 4, 5, 6, 7, b"X", 0, 1, 0, 0), True),
        (M.MAVLink_collision_message(0, 1, 0, 0, 1.0, 2.0, 3.0), True),
        (M.MAVLink_command_long_message(1, 1, 400, 0, 1, 0, 0, 0, 0, 0, 0), False),
        (M.MAVLink_setup_signing_message(1, 1, list(OTHER_KEY), 0), False),
        (M.MAVLink_param_set_message(1, 1, b"SYS_FAILURE_EN", 1.0, 6), False),
    ],
)
def test_required_mode_accepts_only_the_px4_allow_list_unsigned(message, allowed):
    messages, counters = receive(state(SigningMode.REQUIRED), message.pack(signer(None)))
    assert (len(messages) == 1) is allowed
    assert counters.rx_sign_unsigned == (0 if allowed else 1)


def test_mavlink1_is_dropped_when_required_and_accepted_when_optional():
    _, required = receive(state(SigningMode.REQUIRED), heartbeat_v1())
    assert required.rx_sign_v1_dropped == 1 and required.rx_messages == 0
    _, optional = receive(state(SigningMode.OPTIONAL), heartbeat_v1())
    assert optional.rx_messages == 1


def test_replays_are_rejected():
    mav = signer(KEY, timestamp=NOW)
    first, second = ping(mav, 1), ping(mav, 2)
    older = ping(signer(KEY, timestamp=NOW - 10), 3)
    messages, counters = receive(state(SigningMode.REQUIRED), first, first, second, first, older)
    assert [m.seq for m in messages] == [1, 2]
    assert counters.rx_sign_replay == 3


def test_a_replay_inside_one_datagram_is_rejected():
    frame = ping(signer(KEY, timestamp=NOW))
    messages, counters = receive(state(SigningMode.REQUIRED), frame + frame)
    assert len(messages) == 1 and counters.rx_sign_replay == 1


def test_streams_are_separate_per_link_id_sysid_compid():
    frames = [ping(signer(KEY, sysid=s, compid=c, link_id=l, timestamp=NOW)) for s, c, l in
              [(255, 190, 0), (255, 190, 1), (254, 190, 0), (255, 191, 0)]]
    messages, _ = receive(state(SigningMode.REQUIRED), *frames)
    assert len(messages) == 4


def test_a_new_stream_more_than_60_s_behind_is_rejected():
    signing = state(SigningMode.REQUIRED)
    stale = ping(signer(KEY, sysid=10, timestamp=NOW - NEW_STREAM_MAX_AGE - 1))
    fresh = ping(signer(KEY, sysid=11, timestamp=NOW - NEW_STREAM_MAX_AGE + 100))
    messages, counters = receive(signing, stale, fresh)
    assert [m.get_srcSystem() for m in messages] == [11] and counters.rx_sign_stale_stream == 1


def test_a_forged_frame_cannot_lock_out_genuine_ones():
    """A forged frame (wrong key) with the largest timestamp, then genuine frames: accepted."""
    signing = state(SigningMode.REQUIRED)
    forged = ping(signer(OTHER_KEY, timestamp=2**48 - 2), 99)
    genuine = signer(KEY, timestamp=NOW)
    messages, counters = receive(signing, forged, ping(genuine, 1), forged, ping(genuine, 2))
    assert [m.seq for m in messages] == [1, 2]
    assert counters.rx_sign_bad_signature == 2
    assert signing.current_timestamp() < NOW + 10  # our timestamp did not jump either


def test_outgoing_frames_are_signed_and_verify_with_pymavlink():
    signing = state(SigningMode.REQUIRED)
    packers = [mavlink.MAVLink(None, srcSystem=1, srcComponent=1) for _ in range(2)]
    frames = [signing.pack(M.MAVLink_ping_message(i, i, 0, 0), packers[i % 2], i % 2) for i in range(4)]
    receiver = mavlink.MAVLink(None)
    receiver.signing.secret_key = KEY
    decoded = [receiver.decode(bytearray(f)) for f in frames]
    assert all(m.get_signed() for m in decoded)
    stamps = [int.from_bytes(f[-12:-6], "little") for f in frames]
    assert stamps == sorted(set(stamps)) and stamps[0] > NOW
    assert state(SigningMode.OFF).pack(M.MAVLink_ping_message(0, 0, 0, 0), packers[0], 0)[2] == 0


def test_key_store_is_owner_only_and_round_trips(tmp_path):
    store = KeyStore(tmp_path / "instance" / "mavlink_signing.key")
    assert store.load() is None
    store.save(KEY, 12345)
    assert stat.S_IMODE(store.path.stat().st_mode) == FILE_MODE
    assert store.load() == (KEY, 12345)
    store.clear()
    assert store.load() is None


def test_initial_state_prefers_the_configured_key(tmp_path):
    store = KeyStore(tmp_path / "k")
    store.save(OTHER_KEY, 7)
    assert initial_signing_state("optional", None, None, store).key == OTHER_KEY
    assert initial_signing_state("required", KEY.hex(), None, store).key == KEY
    key_file = tmp_path / "user.key"
    key_file.write_text(KEY.hex() + "\n")
    assert read_key_file(key_file) == (KEY, 0)
    assert initial_signing_state("required", None, key_file, store).mode is SigningMode.REQUIRED


@pytest.mark.parametrize(
    "key_hex, key_file_text",
    [("zz" * 32, None), (KEY.hex()[:-2], None), (None, "not a key"), (None, KEY.hex() + " x"),
     (KEY.hex(), KEY.hex())],
)
def test_bad_keys_are_refused_without_echoing_them(tmp_path, key_hex, key_file_text):
    key_file = None
    if key_file_text is not None:
        key_file = tmp_path / "user.key"
        key_file.write_text(key_file_text)
    with pytest.raises(SigningKeyError) as info:
        initial_signing_state("optional", key_hex, key_file, KeyStore(tmp_path / "k"))
    assert KEY.hex()[:16] not in str(info.value) and "zzzz" not in str(info.value)


def test_required_without_any_key_is_a_configuration_error(tmp_path):
    with pytest.raises(SigningKeyError, match="needs a key"):
        initial_signing_state("required", None, None, KeyStore(tmp_path / "k"))
