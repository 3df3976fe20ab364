"""latent.read_gnss and latent.read_ngl_steps (the C++ io GNSS readers, docs/data.md "GNSS
coordinate series"): each format on small files written here, the options, the errors with their
file/line/column/value, and the example series of ../shared/data/gnss when it is there."""

import gzip
import os
import pathlib

import numpy as np
import pytest

import latent

MOM = """# sampling period 1.000000
# offset 55285.000000
# offset 55100.5
55000.5 -0.01165
55001.5 -0.01102
55003.5 0.00250
"""

TENV3 = (
    "site YYMMMDD yyyy.yyyy __MJD week d reflon _e0(m) __east(m) ____n0(m) _north(m) u0(m) "
    "____up(m) _ant(m) sig_e(m) sig_n(m) sig_u(m) __corr_en __corr_eu __corr_nu _latitude(deg) "
    "_longitude(deg) __height(m)\n"
    "ABCD 95MAY19 1995.3785 49856  801 5   91.1    385  0.888603   3282129  0.602585  3624  "
    "0.707878  0.0000 0.002231 0.001932 0.008643 -0.009728 -0.044382 -0.198749  29.6573392384 "
    "-268.8960142076  3624.70788\n"
    "ABCD 95MAY20 1995.3812 49857  801 6   91.1    385  0.913134   3282129  0.597342  3624  "
    "0.721752  0.0000 0.002567 0.002110 0.009596 -0.134953 -0.142806 -0.121507  29.6573391912 "
    "-268.8960139543  3624.72175\n")

POS = (
    "PBO Station Position Time Series. Reference Frame : ITRF08\n"
    "Format Version: 1.1.0\n"
    "4-character ID: ABCD\n"
    "End Field Description\n"
    "*YYYYMMDD HHMMSS JJJJJ.JJJJ X Y Z Sx Sy Sz Rxy Rxz Ryz NLat Elong Height dN dE dU Sn Se Su "
    "Rne Rnu Reu Soln\n"
    " 20060608 120000 53894.5000 -2728552.75872 -4059578.68050  4080378.65052  0.00524  0.00799  "
    "0.00709  0.845 -0.808 -0.830      40.0244418478  236.0938835998  489.00262    -0.12280   "
    "0.06265   0.00276    0.00312  0.00246  0.01122 -0.159 -0.205  0.127 rapid\n"
    " 20060609 120000 53895.5000 -2728552.75864 -4059578.68047  4080378.65349  0.00305  0.00468  "
    "0.00411  0.833 -0.797 -0.841      40.0244418688  236.0938836005  489.00448    -0.12046   "
    "0.06271   0.00462    0.00178  0.00149  0.00654 -0.108 -0.224  0.150 rapid\n")


def write(path: pathlib.Path, text: str) -> pathlib.Path:
    path.write_text(text)
    return path


def test_mom(tmp_path):
    s = latent.read_gnss(write(tmp_path / "dobs.mom", MOM))
    assert isinstance(s, latent.GnssSeries)
    assert s.format == "mom" and s.station == "dobs" and s.component == "" and s.unit == "m"
    assert isinstance(s.mjd, np.ndarray) and s.mjd.dtype == np.float64
    assert s.mjd.tolist() == [55000.5, 55001.5, 55003.5]
    assert s.value.tolist() == [-0.01165, -0.01102, 0.00250]
    assert s.sigma.size == 0
    assert s.offsets_mjd == [55100.5, 55285.0]
    assert s.sampling_period_days == 1.0
    assert len(s) == 3
    r = repr(s)
    assert r.startswith("<latent.GnssSeries dobs (mom): 3 epochs from MJD 55000.5 to 55003.5")
    assert "2 offsets" in r
    assert set(s.to_dict()) >= {"mjd", "value", "sigma", "station", "offsets_mjd"}


@pytest.mark.parametrize("component, value, sigma", [
    ("east", [385.888603, 385.913134], [0.002231, 0.002567]),
    ("n", [3282129.602585, 3282129.597342], [0.001932, 0.002110]),
    ("up", [3624.707878, 3624.721752], [0.008643, 0.009596]),
])
def test_tenv3(tmp_path, component, value, sigma):
    s = latent.read_gnss(write(tmp_path / "ABCD.tenv3", TENV3), component=component)
    assert s.format == "tenv3" and s.station == "ABCD"
    assert s.component == {"n": "north"}.get(component, component)
    assert s.mjd.tolist() == [49856.0, 49857.0]
    # Integer part + fractional part, summed in double precision (as C++ does).
    assert s.value.tolist() == [float(int(v)) + round(v - int(v), 6) for v in value]
    assert s.sigma.tolist() == sigma
    assert "with sigma" in repr(s)


def test_pos_gzip_and_pathlike(tmp_path):
    path = tmp_path / "ABCD.pos.gz"
    with gzip.open(path, "wt") as f:
        f.write(POS)
    s = latent.read_gnss(path, component="north")
    assert s.format == "pos" and s.station == "ABCD" and s.component == "north"
    assert s.mjd.tolist() == [53894.5, 53895.5]
    assert s.value.tolist() == [-0.12280, -0.12046]
    assert s.sigma.tolist() == [0.00312, 0.00178]
    assert latent.read_gnss(str(path), component="U").value.tolist() == [0.00276, 0.00462]


def test_csv_columns_and_format(tmp_path):
    s = latent.read_gnss(write(tmp_path / "cola.csv", '"mjd","dE_m"\n51130.5,0.11863\n51179.5,0.1\n'))
    assert s.format == "csv" and s.component == "dE_m" and s.station == "cola"
    assert s.value.tolist() == [0.11863, 0.1]
    p = write(tmp_path / "multi.txt", "epoch,dE,dN\n55000,1,2\n55001,3,4\n")
    s = latent.read_gnss(p, format="csv", time_column="epoch", value_column="dN")
    assert s.mjd.tolist() == [55000.0, 55001.0] and s.value.tolist() == [2.0, 4.0]


def test_errors(tmp_path):
    with pytest.raises(ValueError, match="nope.mom"):
        latent.read_gnss(tmp_path / "nope.mom")
    p = write(tmp_path / "e.mom", "")
    with pytest.raises(ValueError, match="e.mom: empty file"):
        latent.read_gnss(p)
    p = write(tmp_path / "bad.mom", "55000.5 0.1\n55001.5 abc\n")
    with pytest.raises(ValueError) as e:
        latent.read_gnss(p)
    assert f"{p}:2: column 2 (value): cannot parse \"abc\"" in str(e.value)
    p = write(tmp_path / "dup.mom", "55000.5 0.1\n55000.5 0.2\n")
    with pytest.raises(ValueError, match="2: epoch MJD 55000.5 repeats line 1"):
        latent.read_gnss(p)
    t = write(tmp_path / "ABCD.tenv3", TENV3)
    with pytest.raises(ValueError, match="three components; choose north, east or up"):
        latent.read_gnss(t)
    with pytest.raises(ValueError, match="component \"west\""):
        latent.read_gnss(t, component="west")
    with pytest.raises(ValueError, match="one component"):
        latent.read_gnss(write(tmp_path / "d.mom", MOM), component="up")
    with pytest.raises(ValueError, match="GNSS format \"rinex\""):
        latent.read_gnss(t, format="rinex")
    p = write(tmp_path / "m.csv", "mjd,dE,dN\n1,2,3\n")
    with pytest.raises(ValueError, match=r"2 columns besides the time column 'mjd' \(dE, dN\)"):
        latent.read_gnss(p)


def test_ngl_steps(tmp_path):
    p = write(tmp_path / "steps.txt",
              "ABCD  96APR01  1  ASH700936A_M    NONE\n"
              "AB01  02NOV03  2  0.9 187.56 7.9 ak0023dtb5p\n"
              "ABCD  95MAY19  2  0.9 158.74 6.1 us2008pxa8\n")
    steps = latent.read_ngl_steps(p, "abcd")
    assert [s["mjd"] for s in steps] == [49856.0, 50174.0]
    assert [s["code"] for s in steps] == [2, 1]
    assert [s["earthquake"] for s in steps] == [True, False]
    assert steps[1]["description"] == "ASH700936A_M NONE"
    assert latent.read_ngl_steps(p, "ZZZZ") == []
    bad = write(tmp_path / "bad_steps.txt", "ABCD 95FOO19 1 x\n")
    with pytest.raises(ValueError) as e:
        latent.read_ngl_steps(bad, "ABCD")
    assert f"{bad}:1: column 2 (YYMMMDD): date \"95FOO19\"" in str(e.value)


# ---------------------------------------------------------------------------------------------
# Reference: the example series of ../shared/data/gnss (skipped without it)


def gnss_dir():
    env = os.environ.get("LATENT_SHARED_DATA")
    shared = pathlib.Path(env) if env else pathlib.Path(__file__).resolve().parents[3] / "shared" / "data"
    d = shared / "gnss"
    return d if d.is_dir() else None


@pytest.mark.skipif(gnss_dir() is None, reason="../shared/data/gnss not present")
def test_reference_series():
    d = gnss_dir()
    dobs = latent.read_gnss(d / "dobs_gmwmx_example.mom")
    assert len(dobs) == 5559 and dobs.offsets_mjd == [55285.0, 58287.770833]
    mom = latent.read_gnss(d / "cola_PBO_dE.mom")
    csv = latent.read_gnss(d / "cola_PBO_dE.csv")
    assert len(mom) == 7047 and len(mom.offsets_mjd) == 4
    assert np.array_equal(mom.mjd, csv.mjd) and np.array_equal(mom.value, csv.value)
    lhas = latent.read_gnss(d / "LHAS_NGL_example.tenv3", component="up")
    assert len(lhas) == 3631 and lhas.mjd[0] == 49856.0 and lhas.station == "LHAS"
    p156 = latent.read_gnss(d / "P156_PBO_example.pos", component="east")
    assert p156.mjd[0] == 53894.5 and p156.value[0] == 0.06265 and p156.station == "P156"
