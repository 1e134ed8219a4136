"""`python -m coefficients`: every user mistake is one `error:` line on stderr, exit 2, nothing written."""

import hashlib
import json

import pytest

import coefficients
from coefficients.__main__ import main as cli
from coefficients.synthesize import synthesize_to_folder


def _snapshot(root):
    return {str(p.relative_to(root)): (hashlib.sha1(p.read_bytes()).hexdigest() if p.is_file() else "dir")
            for p in sorted(root.rglob("*"))}


@pytest.fixture(scope="module")
def ws(tmp_path_factory):
    root = tmp_path_factory.mktemp("cli")
    synthesize_to_folder(coefficients.load("hong2022"), root / "camp", noise=0.02, seed=1)
    (root / "exists.toml").write_text("name = 'x'\n")
    (root / "beside.json").write_text("{}")
    (root / "exists.csv").write_text("time\n")
    (root / "adir").mkdir()
    (root / "adir.toml").mkdir()
    (root / "latin1.toml").write_bytes(b'name = "caf\xe9"\n')
    (root / "latin1.csv").write_bytes(b"time,u\n0,\xe9\n")
    (root / "broken.toml").write_text("name = [unclosed\n")
    synthesize_to_folder(coefficients.load("hong2022"), root / "camp_latin1")
    (root / "camp_latin1" / "towing_xpos.csv").write_bytes(b"speed,force\n0.2,\xff\xfe\n")
    synthesize_to_folder(coefficients.load("hong2022"), root / "camp_broken")
    (root / "camp_broken" / "campaign.toml").write_text("[vehicle\nname = 1\n")
    synthesize_to_folder(coefficients.load("hong2022"), root / "camp_filenum")
    p = root / "camp_filenum" / "campaign.toml"
    p.write_text(p.read_text().replace('file = "towing_xpos.csv"', "file = 3", 1))
    synthesize_to_folder(coefficients.load("hong2022"), root / "camp_dirfile")
    (root / "camp_dirfile" / "rotating_arm.csv").unlink()
    (root / "camp_dirfile" / "rotating_arm.csv").mkdir()
    header = "time,x,y,z,psi,u,v,w,r,tau_X,tau_Z,tau_N\n"
    rows = "".join(f"{0.1 * k},0,0,20,0,0.5,0,0,0,10,0,0\n" for k in range(20))
    (root / "bad_number.csv").write_text(header + rows + "2.0,0,0,20,0,abc,0,0,0,10,0,0\n")
    (root / "no_input.csv").write_text("time,z,psi,u,v,w,r\n" + "".join(f"{k},20,0,0.5,0,0,0\n" for k in range(20)))
    (root / "time_back.csv").write_text(header + rows + "0.5,0,0,20,0,0.5,0,0,0,10,0,0\n")
    return root


CASES = {
    "campaign missing": ["estimate", "{r}/nowhere", "-o", "{r}/new.toml"],
    "campaign is a file": ["estimate", "{r}/exists.toml", "-o", "{r}/new.toml"],
    "output exists": ["estimate", "{r}/camp", "-o", "{r}/exists.toml"],
    "output is a folder": ["estimate", "{r}/camp", "-o", "{r}/adir.toml"],
    "output not .toml": ["estimate", "{r}/camp", "-o", "{r}/new.txt"],
    "JSON report beside exists": ["estimate", "{r}/camp", "-o", "{r}/beside.toml"],
    "output under a file": ["estimate", "{r}/camp", "-o", "{r}/exists.csv/new.toml"],
    "non-UTF-8 CSV": ["estimate", "{r}/camp_latin1", "-o", "{r}/new.toml"],
    "malformed campaign.toml": ["estimate", "{r}/camp_broken", "-o", "{r}/new.toml"],
    "file is a number": ["estimate", "{r}/camp_filenum", "-o", "{r}/new.toml"],
    "directory where a CSV is expected": ["estimate", "{r}/camp_dirfile", "-o", "{r}/new.toml"],
    "unknown prior": ["estimate", "{r}/camp", "-o", "{r}/new.toml", "--prior", "nosuchset"],
    "prior is a directory": ["estimate", "{r}/camp", "-o", "{r}/new.toml", "--prior", "{r}/adir.toml"],
    "plots folder exists": ["estimate", "{r}/camp", "-o", "{r}/new.toml", "--plots", "{r}/adir"],
    "bad method": ["estimate", "{r}/camp", "-o", "{r}/new.toml", "--method", "bogus"],
    "empty name": ["estimate", "{r}/camp", "-o", "{r}/new.toml", "--name", " "],
    "show unknown set": ["show", "nosuchset"],
    "show speed 0": ["show", "hong2022", "--speed", "0"],
    "show speed nan": ["show", "hong2022", "--speed", "nan"],
    "show speed text": ["show", "hong2022", "--speed", "fast"],
    "show non-UTF-8": ["show", "{r}/latin1.toml"],
    "show malformed": ["show", "{r}/broken.toml"],
    "show a directory": ["show", "{r}/adir"],
    "synthesize into existing folder": ["synthesize", "--set", "hong2022", "-o", "{r}/adir"],
    "synthesize noise nan": ["synthesize", "--set", "hong2022", "-o", "{r}/newcamp", "--noise", "nan"],
    "synthesize noise negative": ["synthesize", "--set", "hong2022", "-o", "{r}/newcamp", "--noise", "-0.1"],
    "synthesize ar1 1": ["synthesize", "--set", "hong2022", "-o", "{r}/newcamp", "--ar1", "1"],
    "synthesize run bias inf": ["synthesize", "--set", "hong2022", "-o", "{r}/newcamp", "--run-bias", "inf"],
    "synthesize unknown set": ["synthesize", "--set", "nosuchset", "-o", "{r}/newcamp"],
    "synthesize seed text": ["synthesize", "--set", "hong2022", "-o", "{r}/newcamp", "--seed", "x"],
    "identify dt 0": ["identify", "--rollout", "--dt", "0", "-o", "{r}/new.toml"],
    "identify dt nan": ["identify", "--rollout", "--dt", "nan", "-o", "{r}/new.toml"],
    "identify dt > duration": ["identify", "--rollout", "--dt", "5", "--duration", "1", "-o", "{r}/new.toml"],
    "identify negative duration": ["identify", "--rollout", "--duration", "-5", "-o", "{r}/new.toml"],
    "identify missing log": ["identify", "{r}/nolog.csv", "-o", "{r}/new.toml"],
    "identify log is a directory": ["identify", "{r}/adir", "-o", "{r}/new.toml"],
    "identify non-UTF-8 log": ["identify", "{r}/latin1.csv", "-o", "{r}/new.toml"],
    "identify bad number": ["identify", "{r}/bad_number.csv", "-o", "{r}/new.toml"],
    "identify no input columns": ["identify", "{r}/no_input.csv", "-o", "{r}/new.toml"],
    "identify time backwards": ["identify", "{r}/time_back.csv", "-o", "{r}/new.toml"],
    "identify neither log nor rollout": ["identify", "-o", "{r}/new.toml"],
    "identify both log and rollout": ["identify", "{r}/bad_number.csv", "--rollout", "-o", "{r}/new.toml"],
    "identify output exists": ["identify", "--rollout", "-o", "{r}/exists.toml"],
    "identify save-log exists": ["identify", "--rollout", "-o", "{r}/new.toml", "--save-log", "{r}/exists.csv"],
    "identify unknown set": ["identify", "--rollout", "--set", "nosuchset", "-o", "{r}/new.toml"],
    "identify bad method": ["identify", "--rollout", "--method", "magic", "-o", "{r}/new.toml"],
    "identify segment 0": ["identify", "--rollout", "--method", "output-error", "--segment", "0", "-o",
                           "{r}/new.toml"],
    "reproduce into existing folder": ["reproduce", "-o", "{r}/adir"],
    "no subcommand": [],
    "unknown subcommand": ["frobnicate"],
    "unknown option": ["show", "hong2022", "--colour"],
}


@pytest.mark.parametrize("case", list(CASES))
def test_user_mistake_is_one_error_line(case, ws, capsys):
    argv = [a.replace("{r}", str(ws)) for a in CASES[case]]
    before = _snapshot(ws)
    assert cli(argv) == 2
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), captured.err
    assert "Traceback" not in captured.err + captured.out
    assert _snapshot(ws) == before, "something was written"


def _negated_surge_towing(folder, directions=("pos", "neg"), noise=0.0):
    synthesize_to_folder(coefficients.load("hong2022"), folder, noise=noise, seed=1)
    for d in directions:
        p = folder / f"towing_x{d}.csv"
        lines = p.read_text().splitlines()
        rows = [f"{s},{-float(f)!r}" for s, f in (line.split(",") for line in lines[1:])]
        p.write_text("\n".join([lines[0], *rows]) + "\n")


def test_negated_surge_towing_is_flagged(tmp_path, capsys):
    # before: X_uu = -3.59 (true -18.20), exit 0, no warning. Now the towing fits' signs name the culprits.
    _negated_surge_towing(tmp_path / "camp")
    for extra in ([], ["--strict"]):
        assert cli(["estimate", str(tmp_path / "camp"), "-o", str(tmp_path / "out.toml"), *extra]) == 2
        err = capsys.readouterr().err
        assert len(err.splitlines()) == 1 and "X_uu" in err and "towing x" in err and "wrong sign" in err
        assert not (tmp_path / "out.toml").exists()


def test_one_bad_direction_warns_and_strict_fails(tmp_path, capsys):
    _negated_surge_towing(tmp_path / "camp", directions=("pos",), noise=0.02)  # a valid set, but implausible
    out = tmp_path / "out.toml"
    assert cli(["estimate", str(tmp_path / "camp"), "-o", str(out), "--strict"]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "--strict" in err and "X_uu" in err
    assert not out.exists() and not out.with_suffix(".json").exists()
    assert cli(["estimate", str(tmp_path / "camp"), "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "WARNING" in printed and "towing x+" in printed and "X_uu" in printed
    warnings = json.loads(out.with_suffix(".json").read_text())["warnings"]
    kinds = {(w["name"], w["kind"]) for w in warnings}
    assert {("X_u", "sign"), ("X_uu", "sign"), ("X_uu", "disagreement")} <= kinds


def test_honest_campaign_has_no_warning(tmp_path, capsys):
    synthesize_to_folder(coefficients.load("hong2022"), tmp_path / "camp", noise=0.02, seed=3)
    assert cli(["estimate", str(tmp_path / "camp"), "-o", str(tmp_path / "o.toml"), "--strict"]) == 0
    assert "no problem found" in capsys.readouterr().out
    assert json.loads((tmp_path / "o.json").read_text())["warnings"] == []
