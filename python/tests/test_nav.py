"""latent's navigation readers (RTKLIB .pos, .tag, raw IMU CSV) and the recorded-drive import
(imu_from_rtklib, gnss_from_rtklib, align_static_then_course), against synthetic files whose
values the tests compute themselves, and on the rtklibexplorer drive when ../shared/data is
there. The C++ tests are not callable from here: parity is checked by recomputing in NumPy."""

import datetime
import math
import os
import pathlib
import struct

import numpy as np
import pytest

import latent

DEG = math.pi / 180.0
G = 9.80665  # the unit g of the IMU CSV
OMEGA_IE = 7.292115e-5  # Earth rotation rate [rad/s]


def gpst(date: str, time: str) -> float:
    """GPST seconds since 1970 of "YYYY/MM/DD" "HH:MM:SS.sss" (Unix-like, no leap seconds)."""
    d = datetime.date(*(int(v) for v in date.split("/")))
    h, m, s = time.split(":")
    days = (d - datetime.date(1970, 1, 1)).days
    return days * 86400 + int(h) * 3600 + int(m) * 60 + float(s)


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def C_nb(roll, pitch, yaw):
    """ZYX Euler convention: C_nb = Rz(yaw)·Ry(pitch)·Rx(roll)."""
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


# ---------------------------------------------------------------------------------------------
# Synthetic files

POS_HEADER = ("%  GPST            latitude(deg) longitude(deg) height(m)   Q  ns   sdn(m)   sde(m)"
              "   sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio")
POS_VEL_HEADER = POS_HEADER + ("  vn(m/s)  ve(m/s)  vu(m/s)  sdvn  sdve  sdvu  sdvne  sdveu"
                               "  sdvun")

# date, time, lat, lon, h, Q, ns, sdn, sde, sdu, sdne, sdeu, sdun, age, ratio, [vn ve vu sdvn
# sdve sdvu sdvne sdveu sdvun]
EPOCHS = [
    ("2025/07/08", "19:34:18.499", 40.0966268, -105.1474483, 1601.474, 1, 21, 0.0098995,
     0.0098995, 0.01, 0.001, -0.002, 0.003, 0.0, 0.0,
     (0.01, -0.002, 0.009, 0.0586899, 0.0586899, 0.0586899, 0.0, 0.0, 0.0)),
    ("2025/07/08", "19:34:18.749", 40.0966269, -105.1474482, 1601.476, 1, 21, 0.0098995,
     0.0098995, 0.0100000, 0.0, 0.0, 0.0, 0.25, 3.5,
     (0.001, 0.002, -0.006, 0.0558614, 0.0558614, 0.0558614, 0.001, 0.0, -0.001)),
    ("2025/07/08", "19:34:18.999", 40.0966270, -105.1474481, 1601.5, 2, 12, 0.1, 0.2, 0.3, 0.0,
     0.0, 0.0, 1.0, 1.5,
     (-0.005, 0.003, -0.001, 0.0615183, 0.0615183, 0.0615183, 0.0, 0.0, 0.0)),
]


def write_pos(path: pathlib.Path, epochs, velocity: bool) -> pathlib.Path:
    lines = ["% program   : RTKLIB ver.demo5", POS_VEL_HEADER if velocity else POS_HEADER]
    for e in epochs:
        fields = [e[0], e[1]] + [repr(float(v)) for v in e[2:5]] + [f"{float(e[5]):.7f}",
                                                                   f"{float(e[6]):.7f}"]
        fields += [repr(float(v)) for v in e[7:15]]
        if velocity:
            fields += [repr(float(v)) for v in e[15]]
        lines.append(" ".join(fields))
    path.write_text("\n".join(lines) + "\n")
    return path


def tag_bytes(tick_f: int, time: int, sec: float, records) -> bytes:
    head = b"TIMETAG RTKLIB demo5".ljust(60, b"\0")
    body = b"".join(struct.pack("<II", t, p) for t, p in records)
    return head + struct.pack("<IId", tick_f, time, sec) + body


def imu_rows(n: int):
    """n samples with irregular ticks (10 or 11 ms steps) and varied values."""
    k = np.arange(n)
    tick = 261906 + 10 * k + (k % 3 == 0).cumsum()
    accel = np.round(np.stack([0.1 + 0.01 * np.sin(k), 0.03 + 0.002 * (k % 7),
                               1.0 + 0.001 * np.cos(k)], axis=1), 3)
    gyro = np.round(np.stack([-0.5 + 0.01 * (k % 11), 3.0 * np.sin(0.1 * k),
                              0.2 - 0.003 * (k % 5)], axis=1), 3)
    return accel, gyro, tick


def write_imu_csv(path: pathlib.Path, accel, gyro, tick, header: bool = True):
    """Writes the CSV with LF line ends; returns the byte offset of each data line."""
    text = "acc_x, acc_y, acc_z, gyro_x, gyro_y, gyro_z, tick\n" if header else ""
    offsets = []
    for a, g, t in zip(accel, gyro, tick):
        offsets.append(len(text.encode()))
        text += ",".join(f"{v:.3f}" for v in (*a, *g)) + f",{int(t)}\n"
    path.write_bytes(text.encode())
    return np.array(offsets, dtype=np.int64)


# ---------------------------------------------------------------------------------------------
# Readers


def test_gpst_of_the_drive_start():
    assert gpst("2025/07/08", "19:34:18.499") == pytest.approx(1752003258.499, abs=1e-9)


@pytest.mark.parametrize("velocity", [True, False])
def test_read_rtklib_pos(tmp_path, velocity):
    path = write_pos(tmp_path / "sol.pos", EPOCHS, velocity)
    s = latent.read_rtklib_pos(path)
    assert isinstance(s, latent.RtklibSolutions)
    n = len(EPOCHS)
    assert len(s) == n
    t = np.array([gpst(e[0], e[1]) for e in EPOCHS])
    np.testing.assert_allclose(s.gpst_s, t, rtol=0, atol=1e-6)
    assert s.gpst_s[0] == pytest.approx(1752003258.499, abs=1e-6)
    for k, name in ((2, "lat_deg"), (3, "lon_deg"), (4, "height_m"), (13, "age_s"),
                    (14, "ratio")):
        np.testing.assert_array_equal(getattr(s, name), [float(e[k]) for e in EPOCHS], name)
    np.testing.assert_array_equal(s.q, [e[5] for e in EPOCHS])
    np.testing.assert_array_equal(s.ns, [e[6] for e in EPOCHS])
    assert s.sd_neu.shape == (n, 3)
    np.testing.assert_array_equal(s.sd_neu, [e[7:10] for e in EPOCHS])
    np.testing.assert_array_equal(s.sd_cross_ne_eu_un, [e[10:13] for e in EPOCHS])
    assert s.velocity_neu.shape == (n, 3) and s.velocity_sd_neu.shape == (n, 3)
    if velocity:
        np.testing.assert_array_equal(s.velocity_neu, [e[15][0:3] for e in EPOCHS])
        np.testing.assert_array_equal(s.velocity_sd_neu, [e[15][3:6] for e in EPOCHS])
        np.testing.assert_array_equal(s.velocity_sd_cross_ne_eu_un, [e[15][6:9] for e in EPOCHS])
    else:
        assert np.isnan(s.velocity_neu).all() and np.isnan(s.velocity_sd_neu).all()
    # The arrays are made once and read-only: no copy per access, no write that C++ would miss.
    assert s.gpst_s is s.gpst_s
    assert not s.sd_neu.flags.writeable
    assert set(s.to_dict()) >= {"gpst_s", "lat_deg", "velocity_neu", "velocity_sd_neu"}


def test_read_rtklib_pos_bad_date(tmp_path):
    path = write_pos(tmp_path / "bad_date.pos", EPOCHS, True)
    lines = path.read_text().splitlines()
    lines[3] = lines[3].replace("2025/07/08", "2025/02/30", 1)  # line 4 of the file
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError) as e:
        latent.read_rtklib_pos(path)
    msg = str(e.value)
    assert f"{path}:4:" in msg and "2025/02/30" in msg, msg


def test_read_rtklib_pos_errors(tmp_path):
    with pytest.raises(ValueError, match="nope.pos"):
        latent.read_rtklib_pos(tmp_path / "nope.pos")
    path = write_pos(tmp_path / "decreasing.pos", [EPOCHS[1], EPOCHS[0]], False)
    with pytest.raises(ValueError) as e:
        latent.read_rtklib_pos(str(path))
    assert f"{path}:4:" in str(e.value), str(e.value)


def test_read_rtklib_time_tag_and_time_at(tmp_path):
    records = [(100, 0), (150, 52), (260, 100), (260, 180), (400, 350)]
    time, sec = 1752003250, 0.375
    path = tmp_path / "log.tag"
    path.write_bytes(tag_bytes(123456, time, sec, records))
    tag = latent.read_rtklib_time_tag(path)
    assert isinstance(tag, latent.RtklibTimeTag)
    assert tag.header == "TIMETAG RTKLIB demo5"
    assert tag.tick_f == 123456
    assert tag.start_gpst_s == time + sec
    np.testing.assert_array_equal(tag.tick_ms, [r[0] for r in records])
    np.testing.assert_array_equal(tag.file_pos, [r[1] for r in records])
    assert len(tag) == len(records)

    # Linear interpolation of tick_ms over file_pos, clamped at both ends (file_pos strictly
    # increasing here, so np.interp brackets as the library does).
    offsets = np.array([0, 1, 26, 52, 53, 99, 100, 140, 180, 181, 300, 350, 351, 10**6])
    expected = tag.start_gpst_s + 1e-3 * np.interp(offsets, [r[1] for r in records],
                                                   [r[0] for r in records])
    got = latent.rtklib_time_at(tag, offsets)
    assert got.shape == offsets.shape
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-9)
    assert latent.rtklib_time_at(tag, 26) == pytest.approx(expected[2], abs=1e-9)
    assert latent.rtklib_time_at(tag, offsets.reshape(2, 7)).shape == (2, 7)
    with pytest.raises(ValueError, match="byte_offsets"):
        latent.rtklib_time_at(tag, [-1])
    with pytest.raises(ValueError, match="byte_offsets"):
        latent.rtklib_time_at(tag, [1.5])

    empty = tmp_path / "empty.tag"
    empty.write_bytes(tag_bytes(0, time, sec, []))
    t0 = latent.read_rtklib_time_tag(empty)
    assert len(t0) == 0 and t0.tick_ms.size == 0
    with pytest.raises(ValueError, match="time tag"):
        latent.rtklib_time_at(t0, [0])


def test_read_rtklib_time_tag_errors(tmp_path):
    records = [(100, 0), (150, 52), (260, 100)]
    truncated = tmp_path / "truncated.tag"
    truncated.write_bytes(tag_bytes(1, 2, 0.5, records) + b"\x01\x02\x03")
    with pytest.raises(ValueError) as e:
        latent.read_rtklib_time_tag(truncated)
    msg = str(e.value)
    assert str(truncated) in msg and f"byte offset {76 + 8 * len(records)}" in msg, msg

    decreasing = tmp_path / "decreasing.tag"
    decreasing.write_bytes(tag_bytes(1, 2, 0.5, [(100, 0), (90, 52)]))
    with pytest.raises(ValueError) as e:
        latent.read_rtklib_time_tag(decreasing)
    msg = str(e.value)
    assert str(decreasing) in msg and "record 1" in msg and "tick_ms" in msg, msg

    short = tmp_path / "short.tag"
    short.write_bytes(b"TIMETAG")
    with pytest.raises(ValueError, match="short.tag"):
        latent.read_rtklib_time_tag(short)


@pytest.mark.parametrize("header", [True, False])
def test_read_rtklib_imu_csv(tmp_path, header):
    accel, gyro, tick = imu_rows(50)
    path = tmp_path / "imu.csv"
    offsets = write_imu_csv(path, accel, gyro, tick, header)
    log = latent.read_rtklib_imu_csv(path)
    assert isinstance(log, latent.RtklibImuLog)
    assert len(log) == 50
    assert log.accel_g.shape == (50, 3) and log.gyro_deg_s.shape == (50, 3)
    np.testing.assert_array_equal(log.accel_g, [[float(f"{v:.3f}") for v in a] for a in accel])
    np.testing.assert_array_equal(log.gyro_deg_s, [[float(f"{v:.3f}") for v in g] for g in gyro])
    np.testing.assert_array_equal(log.tick_ms, tick)
    np.testing.assert_array_equal(log.byte_offset, offsets)
    # CR LF offsets: one more byte per earlier LF-ended line (the header counts).
    earlier = np.arange(50) + (1 if header else 0)
    np.testing.assert_array_equal(log.crlf_offset, offsets + earlier)
    assert log.dropped_first == 0 and log.dropped_last == 0


def test_read_rtklib_imu_csv_truncated_ends(tmp_path):
    accel, gyro, tick = imu_rows(20)
    path = tmp_path / "imu.csv"
    write_imu_csv(path, accel, gyro, tick, header=False)
    text = path.read_bytes()
    first_end = text.index(b"\n")
    # Logging started after the 4th field of line 1 and stopped inside line 20's 3rd field.
    cut_first = text[:first_end].split(b",", 4)[4]
    last_start = text.rstrip(b"\n").rindex(b"\n") + 1
    cut = cut_first + text[first_end:last_start] + text[last_start:last_start + 14]
    path.write_bytes(cut)
    log = latent.read_rtklib_imu_csv(path)
    assert (log.dropped_first, log.dropped_last) == (1, 1)
    np.testing.assert_array_equal(log.tick_ms, tick[1:19])


def test_read_rtklib_imu_csv_decreasing_tick(tmp_path):
    accel, gyro, tick = imu_rows(10)
    tick = tick.copy()
    tick[6] = tick[5] - 1  # data line 7: line 8 of the file with its header
    path = tmp_path / "imu_bad.csv"
    write_imu_csv(path, accel, gyro, tick, header=True)
    with pytest.raises(ValueError) as e:
        latent.read_rtklib_imu_csv(path)
    msg = str(e.value)
    assert f"{path}:8:" in msg and str(tick[6]) in msg and str(tick[5]) in msg, msg


# ---------------------------------------------------------------------------------------------
# Recorded-drive import


def imu_with_tag(tmp_path, n=300, start=(1752003250, 0.25), lag_ms=20, ms_per_tick=1.0):
    """An IMU log and its tag: one record per line, at the line's start, written lag_ms after
    the line's tick (so that the arrival times are exactly linear in the tick)."""
    accel, gyro, tick = imu_rows(n)
    path = tmp_path / "imu.csv"
    offsets = write_imu_csv(path, accel, gyro, tick, header=True)
    crlf = offsets + np.arange(n) + 1
    host = np.round(lag_ms + ms_per_tick * (tick - tick[0])).astype(np.int64)
    tag_path = tmp_path / "imu.csv.tag"
    tag_path.write_bytes(tag_bytes(777, start[0], start[1], zip(host.tolist(), crlf.tolist())))
    return latent.read_rtklib_imu_csv(path), latent.read_rtklib_time_tag(tag_path), tick


def test_imu_from_rtklib_clock_units_and_rotation(tmp_path):
    log, tag, tick = imu_with_tag(tmp_path)
    C = C_nb(0.3, -0.2, 2.0) @ C_nb(math.pi, 0.0, math.pi)
    delay = -0.125
    imu = latent.imu_from_rtklib(log, tag, delay_s=delay, C_bi=C)
    assert isinstance(imu, latent.ImuSamples)
    assert len(imu) == len(log)
    # A straight line in tick, 1 ms per tick.
    t = imu.time_s - imu.time_s[0]
    slope, _ = np.polyfit(tick - tick[0], t, 1)
    assert slope == pytest.approx(1e-3, rel=1e-6)
    assert imu.seconds_per_tick == pytest.approx(1e-3, rel=1e-6)
    # GPST near 1.75e9 s is resolved to one ulp (2.4e-7 s): straight to within a few of them.
    ulp = np.spacing(imu.time_s[-1])
    residual = t - slope * (tick - tick[0])
    assert np.ptp(residual) <= 4 * ulp
    # The arrival times are exactly start + lag + tick: the fitted line reproduces them.
    expected = tag.start_gpst_s + 1e-3 * (20 + tick - tick[0]) + delay
    np.testing.assert_allclose(imu.time_s, expected, rtol=0, atol=4 * ulp)
    # Units, then C_bi.
    np.testing.assert_allclose(imu.gyro_rad_s, (log.gyro_deg_s * DEG) @ C.T, rtol=1e-12,
                               atol=1e-12)
    np.testing.assert_allclose(imu.accel_m_s2, (log.accel_g * G) @ C.T, rtol=1e-12, atol=1e-12)

    plain = latent.imu_from_rtklib(log, tag)  # identity, no delay
    np.testing.assert_allclose(plain.gyro_rad_s, log.gyro_deg_s * DEG, rtol=1e-15, atol=0)
    np.testing.assert_allclose(plain.time_s, imu.time_s - delay, rtol=0, atol=4 * ulp)


def test_imu_from_rtklib_errors(tmp_path):
    log, tag, _ = imu_with_tag(tmp_path, ms_per_tick=2.0)
    with pytest.raises(ValueError, match="ms of GPST per tick"):
        latent.imu_from_rtklib(log, tag)
    with pytest.raises(ValueError, match="C_bi"):
        latent.imu_from_rtklib(log, tag, C_bi=np.eye(2))
    with pytest.raises(TypeError, match="RtklibImuLog"):
        latent.imu_from_rtklib(tag, tag)


def drive_epochs():
    """4 Hz epochs over 4 s, some floats (q = 2), the first of one second among them."""
    base = gpst("2025/07/08", "19:34:18.499")
    out = []
    for k in range(16):
        t = 18.499 + 0.25 * k
        sec = f"{int(t):02d}.{round((t - int(t)) * 1000):03d}"
        q = 2 if k in (2, 5, 7, 11) else 1
        v = (1.0 + 0.1 * k, -0.5 * k, 0.01 * k, 0.05, 0.05, 0.05, 0.0, 0.0, 0.0)
        out.append(("2025/07/08", f"19:34:{sec}", 40.0966268 + 1e-7 * k, -105.1474483 + 1e-7 * k,
                    1601.474 + 0.01 * k, q, 20, 0.01, 0.01, 0.02, 0.0, 0.0, 0.0, 0.0, 5.0, v))
    assert out[0][1] == "19:34:18.499" and gpst(out[0][0], out[0][1]) == base
    return out


def test_gnss_from_rtklib_thinning_and_units(tmp_path):
    epochs = drive_epochs()
    sol = latent.read_rtklib_pos(write_pos(tmp_path / "drive.pos", epochs, True))
    all_fixed = latent.gnss_from_rtklib(sol)
    keep = sol.q <= 1
    np.testing.assert_array_equal(all_fixed.time_s, sol.gpst_s[keep])
    np.testing.assert_array_equal(all_fixed.lat_rad, np.deg2rad(sol.lat_deg[keep]))
    np.testing.assert_allclose(all_fixed.lon_rad, sol.lon_deg[keep] * DEG, rtol=1e-15)
    np.testing.assert_array_equal(all_fixed.h_m, sol.height_m[keep])
    v = sol.velocity_neu[keep]
    np.testing.assert_array_equal(all_fixed.velocity_ned, np.stack([v[:, 0], v[:, 1], -v[:, 2]],
                                                                   axis=1))
    assert len(latent.gnss_from_rtklib(sol, max_q=2)) == len(sol)

    # 1 Hz: the first fixed epoch of each second.
    thinned = latent.gnss_from_rtklib(sol, max_q=1, rate_hz=1.0)
    t = sol.gpst_s[keep]
    seconds = np.floor(t * 1.0 + 1e-9)
    first = np.r_[True, seconds[1:] != seconds[:-1]]
    np.testing.assert_array_equal(thinned.time_s, t[first])
    # The float epochs at the start of 20 s and 21 s give way to the next fixed one.
    assert np.round(thinned.time_s % 60, 3).tolist() == [18.499, 19.249, 20.499, 21.499,
                                                        22.249]
    assert len(thinned) == len(np.unique(seconds))

    no_vel = latent.read_rtklib_pos(write_pos(tmp_path / "nv.pos", epochs, False))
    assert np.isnan(latent.gnss_from_rtklib(no_vel).velocity_ned).all()
    with pytest.raises(ValueError, match="rate_hz"):
        latent.gnss_from_rtklib(sol, rate_hz=-1.0)


def test_align_static_then_course_synthetic():
    roll, pitch, yaw_rest = 0.03, -0.02, 0.7
    g = 9.80
    t0 = 1000.0
    time_s = np.arange(99900, 100801) / 100.0  # 999.00 … 1008.00 s at 100 Hz
    # The GNSS: at rest at 1 Hz until 1005 s (2 m/s: the lead-in ends), then 6 m/s from 1006 s.
    fix_t = np.arange(1000, 1009).astype(float)
    vel = np.zeros((fix_t.size, 3))
    vel[5] = (2.0, 0.0, 0.0)
    vel[6:] = (3.0, -3.0 * math.sqrt(3.0), 0.1)
    lat, lon, h = 40.1 * DEG, -105.1 * DEG, 1600.0
    gnss = latent.gnss_fixes(fix_t, np.full(fix_t.size, lat), np.full(fix_t.size, lon),
                             np.full(fix_t.size, h), vel)
    yaw = math.atan2(vel[6, 1], vel[6, 0])

    # Specific force at rest f^b = −C_bn g^n with known roll/pitch, ± a small alternating term.
    C_bn_rest = C_nb(roll, pitch, yaw_rest).T
    f = -C_bn_rest @ np.array([0.0, 0.0, g])
    accel = np.tile(f, (time_s.size, 1))
    accel[:, 0] += 1e-3 * (-1.0) ** np.arange(time_s.size)
    # Gyro: the Earth rate in the drive-off attitude plus a bias.
    bias = np.array([1e-3, -2e-3, 5e-4])
    w_ie_n = OMEGA_IE * np.array([math.cos(lat), 0.0, -math.sin(lat)])
    gyro = np.tile(C_nb(roll, pitch, yaw).T @ w_ie_n + bias, (time_s.size, 1))
    imu = latent.imu_samples(time_s, gyro, accel)

    a = latent.align_static_then_course(imu, gnss)
    assert isinstance(a, latent.Alignment)
    lead_in = (time_s >= fix_t[0]) & (time_s <= fix_t[5])
    assert a.static_end_s == fix_t[5]
    assert a.static_samples == lead_in.sum() == 501
    assert a.levelled_roll_rad == pytest.approx(roll, abs=1e-6)
    assert a.levelled_pitch_rad == pytest.approx(pitch, abs=1e-6)
    # The same levelling of the lead-in's mean, recomputed.
    m = accel[lead_in].mean(axis=0)
    assert a.levelled_roll_rad == pytest.approx(math.atan2(-m[1], -m[2]), abs=1e-12)
    assert a.levelled_pitch_rad == pytest.approx(math.atan2(m[0], math.hypot(m[1], m[2])),
                                                 abs=1e-12)
    # The library's one-pass variance (E[f²] − E[f]²) leaves √(ε·f²) ≈ 1.5e-7·|f| of a constant
    # axis (5e-7 m/s² for the 9.8 m/s² z axis): hence the absolute tolerance.
    np.testing.assert_allclose(a.accel_sd_m_s2, accel[lead_in].std(axis=0, ddof=1), rtol=1e-6,
                               atol=2e-6)
    np.testing.assert_allclose(a.gyro_sd_rad_s, 0.0, atol=1e-9)
    # The aligned state, at the first fix faster than 5 m/s.
    assert a.time_s == fix_t[6]
    assert a.roll_rad == pytest.approx(a.levelled_roll_rad, abs=1e-12)
    assert a.pitch_rad == pytest.approx(a.levelled_pitch_rad, abs=1e-12)
    assert a.yaw_rad == pytest.approx(math.atan2(vel[6, 1], vel[6, 0]), abs=1e-12)
    np.testing.assert_array_equal(a.v_ned, vel[6])
    assert (a.lat_rad, a.lon_rad, a.h_m) == pytest.approx((lat, lon, h), abs=1e-9)
    np.testing.assert_allclose(a.gyro_bias_rad_s, bias, rtol=0, atol=1e-9)
    d = a.to_dict()
    assert d["static_samples"] == 501 and len(d["v_ned"]) == 3

    # Not enough of a lead-in, and no drive-off.
    with pytest.raises(ValueError, match="at least 100"):
        latent.align_static_then_course(imu, latent.gnss_fixes(fix_t[5:], np.full(4, lat),
                                                               np.full(4, lon), np.full(4, h),
                                                               vel[5:]))
    with pytest.raises(ValueError, match="no GNSS fix with a speed above"):
        latent.align_static_then_course(imu, gnss, moving_speed_m_s=10.0)


def test_array_inputs_are_checked():
    with pytest.raises(ValueError, match="n × 3"):
        latent.imu_samples([0.0, 1.0], np.zeros((2, 2)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="strictly increasing"):
        latent.imu_samples([0.0, 0.0], np.zeros((2, 3)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="partly NaN"):
        latent.gnss_fixes([0.0], [0.1], [0.2], [3.0], [[1.0, np.nan, 0.0]])
    assert np.isnan(latent.gnss_fixes([0.0], [0.1], [0.2], [3.0]).velocity_ned).all()


# ---------------------------------------------------------------------------------------------
# Reference: the rtklibexplorer car drive (skipped without ../shared/data)


def shared_data_dir():
    env = os.environ.get("LATENT_SHARED_DATA")
    p = pathlib.Path(env) if env else pathlib.Path(__file__).resolve().parents[2].parent / \
        "shared" / "data"
    return p if p.is_dir() else None


def drive_dir():
    shared = shared_data_dir()
    d = shared / "imu" / "rtklibexplorer" / "data" / "drive_0708" if shared else None
    return d if d is not None and d.is_dir() else None


@pytest.mark.skipif(drive_dir() is None, reason="../shared/data drive_0708 not present")
def test_reference_drive_0708():
    d = drive_dir()
    log = latent.read_rtklib_imu_csv(d / "imu_1934.csv")
    tag = latent.read_rtklib_time_tag(d / "imu_1934.csv.tag")
    mount = C_nb(0.0, -6.79 * DEG, 5.35 * DEG) @ C_nb(180.0 * DEG, 0.0, 180.0 * DEG)
    imu = latent.imu_from_rtklib(log, tag, delay_s=-0.125, C_bi=mount)
    assert len(log) == len(imu) == 54860
    assert imu.seconds_per_tick == pytest.approx(1e-3, rel=1e-2)
    sol = latent.read_rtklib_pos(d / "gnss_1934_sf.pos")
    assert len(sol) == 2197
    assert int((sol.q == 1).sum()) == 2189
    fixed = latent.gnss_from_rtklib(sol, max_q=1)
    assert len(fixed) == 2189
    one_hz = latent.gnss_from_rtklib(sol, max_q=1, rate_hz=1.0)
    assert len(one_hz) == 549
    a = latent.align_static_then_course(imu, fixed, lever_arm_b=(0.0, -0.05, 0.0))
    assert abs(a.roll_rad) < 3 * DEG and abs(a.pitch_rad) < 3 * DEG, (a.roll_rad, a.pitch_rad)
    assert abs(a.levelled_roll_rad) < 3 * DEG and abs(a.levelled_pitch_rad) < 3 * DEG
    assert a.static_samples >= 100 and a.static_end_s > fixed.time_s[0]
