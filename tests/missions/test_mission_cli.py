"""`fcsitl mission upload|download|start|clear` against a running vehicle, .plan and WPL files."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest
from pymavlink import mavutil

from fcsitl.tools.mission_files import read_mission_file
from missions.test_mission_files import EXAMPLE, same_items
from service.harness import REPO, Client, RunningVehicle

pytestmark = pytest.mark.slow
M = mavutil.mavlink
PX4_MISSION = (4 << 16) | (4 << 24)
PX4_HOLD = (4 << 16) | (3 << 24)


def fcsitl(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "fcsitl.cli", *args], cwd=REPO,
                          capture_output=True, text=True, timeout=60)


def test_mission_cli_upload_download_start_clear(tmp_path):
    wpl = EXAMPLE.with_suffix(".waypoints")
    bad = tmp_path / "bad.waypoints"
    bad.write_text(wpl.read_text().replace("\t10.00000000\t1\n", "\t-30.00000000\t1\n", 1))
    # Speedup 5, not lockstep: the `mission clear` CLI takes ~1 s of wall time to start, in which
    # a lockstep vehicle would fly the whole mission (and its RTL) before the clear arrives.
    with RunningVehicle(tmp_path, "--speedup", "5", lockstep=False) as vehicle:
        url = ["--connect", f"udpout:127.0.0.1:{vehicle.gcs_port}"]
        up = fcsitl("mission", "upload", str(EXAMPLE), *url)
        assert up.returncode == 0 and up.stdout.strip() == f"uploaded 6 items from {EXAMPLE}", up.stderr
        down = fcsitl("mission", "download", str(tmp_path / "back.plan"), *url)
        assert down.returncode == 0 and "downloaded 6 items" in down.stdout, down.stderr
        assert same_items(read_mission_file(tmp_path / "back.plan")[0], read_mission_file(EXAMPLE)[0])

        assert fcsitl("mission", "upload", str(wpl), *url).returncode == 0
        assert fcsitl("mission", "download", str(tmp_path / "back.waypoints"), *url).returncode == 0
        back = (tmp_path / "back.waypoints").read_text().splitlines()
        assert back[0] == "QGC WPL 110" and back[1].split("\t")[8:11] == ["47.39774200", "8.54559400", "488.00000000"]
        assert same_items(read_mission_file(tmp_path / "back.waypoints")[0], read_mission_file(wpl)[0])

        refused = fcsitl("mission", "upload", str(bad), *url)
        assert refused.returncode == 1
        assert "INVALID_PARAM7" in refused.stderr and "item 0" in refused.stderr, refused.stderr
        assert fcsitl("mission", "download", str(tmp_path / "kept.waypoints"), *url).returncode == 0
        assert same_items(read_mission_file(tmp_path / "kept.waypoints")[0], read_mission_file(wpl)[0])
        unusable = fcsitl("mission", "upload", str(REPO / "pyproject.toml"), *url)
        assert unusable.returncode == 2 and "not a WPL file" in unusable.stderr

        client = Client(vehicle.gcs_port)
        try:
            client.wait_heartbeat()
            started = fcsitl("mission", "start", *url)
            assert started.returncode == 0 and started.stdout.strip() == "mission started", started.stderr
            seen: dict[str, object] = {}

            def mission_flying(m) -> bool:  # one read loop: neither message is discarded unseen
                if m.get_type() == "HEARTBEAT" and m.get_srcComponent() == 1 and m.custom_mode == PX4_MISSION:
                    seen["heartbeat"] = m
                if m.get_type() == "MISSION_ITEM_REACHED" and m.seq == 0:  # the takeoff item
                    seen["reached"] = m
                return len(seen) == 2

            client.wait(["HEARTBEAT", "MISSION_ITEM_REACHED"], mission_flying, timeout_s=40.0)
            assert seen["heartbeat"].base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED
            cleared = fcsitl("mission", "clear", *url)
            assert cleared.returncode == 0 and cleared.stdout.strip() == "mission cleared"
            client.wait("HEARTBEAT", lambda m: m.get_srcComponent() == 1 and m.custom_mode == PX4_HOLD)
            current = client.wait("MISSION_CURRENT", lambda m: m.mission_state == M.MISSION_STATE_NO_MISSION)
            assert current.total in (0, 65535)
            # Hold where the clear found it (the vehicle flies on while the CLI starts): brake
            # (3 s), then stay there, between the mission's altitudes.
            at_hold = client.wait("GLOBAL_POSITION_INT")
            first = client.wait("GLOBAL_POSITION_INT", lambda m: m.time_boot_ms >= at_hold.time_boot_ms + 3000)
            later = client.wait("GLOBAL_POSITION_INT", lambda m: m.time_boot_ms >= first.time_boot_ms + 3000)
            assert 8.5 <= first.relative_alt / 1000.0 <= 16.5
            assert math.isclose(later.relative_alt / 1000.0, first.relative_alt / 1000.0, abs_tol=0.5)
            assert math.hypot(later.lat - first.lat, later.lon - first.lon) < 50  # 1e-7 deg: < 0.6 m
        finally:
            client.close()
        empty = fcsitl("mission", "start", *url)
        assert empty.returncode == 1 and "no valid mission" in empty.stderr
