"""The workflow at batch scale, through ``make run``'s runner, in a scratch copy (slow).

References: the contract of the workflow issue -- bad data beside good campaigns is reported
(file, row or key) in the console summary, the index and ``smartrotor check``, never a
traceback, never a previous record's numbers; ``make run`` exits 0 (3 with STRICT); a second
run does nothing; adding a record reruns only its own jobs, its campaign's and the index;
removing a campaign removes its page.
"""

import csv
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from smartrotor.rig.sensors import make_campaign

ROOT = Path(__file__).resolve().parents[2]
PY = sys.executable
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))

pytestmark = pytest.mark.slow


def copy_project(dest: Path) -> Path:
    """The workflow, configuration and package beside an empty data/raw (no bundled data)."""
    dest.mkdir(parents=True, exist_ok=True)
    for item in ("Snakefile", "workflow", "config"):
        src = ROOT / item
        (shutil.copytree if src.is_dir() else shutil.copy)(src, dest / item)
    (dest / "data" / "raw").mkdir(parents=True)
    return dest


def env() -> dict:
    return {**os.environ, "PYTHONPATH": str(ROOT)}


def run(project: Path, *args: str, timeout: int = 900) -> subprocess.CompletedProcess:
    return subprocess.run([PY, "-m", "smartrotor.pipeline.runner", "--cores", "2", *args],
                          cwd=project, env=env(), capture_output=True, text=True,
                          timeout=timeout)


def small(folder: Path, seed: int, n: int = 3) -> None:
    """A campaign of n responses at 0 rpm (no friction: cheap) and two ring-downs."""
    responses = [dict(run_id=f"p{i}", file=f"records/p{i}.{('tdms', 'lvm', 'csv')[i % 3]}",
                      series="bench-sweep", rpm=0, excitation_hz=20.0 + 10 * i,
                      voltage_rms=60.0) for i in range(n)]
    ringdowns = [dict(run_id=f"rd{i}", file=f"records/rd{i}.csv", series="rd", zeta=0.2,
                      fn_hz=70.0) for i in range(2)]
    make_campaign(folder, responses, ringdowns, fs=1000.0, duration=2.0, seed=seed)


def edit(path: Path, old: str, new: str) -> None:
    text = path.read_text(encoding="utf8")
    assert old in text, (path, old)
    path.write_text(text.replace(old, new, 1), encoding="utf8")


def rows(path: Path) -> list[dict]:
    with open(path, newline="", encoding="utf8") as handle:
        return list(csv.DictReader(handle))


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    """Two good campaigns and four bad ones, run once through the runner."""
    proj = copy_project(tmp_path_factory.mktemp("batch"))
    raw = proj / "data" / "raw"
    small(raw / "good-a", 1)
    small(raw / "good-b", 2)
    # a row naming a missing file, one leaving the campaign, one reaching into another
    small(raw / "missing-file", 3)
    sheet = raw / "missing-file" / "runsheet.csv"
    text = sheet.read_text(encoding="utf8")
    line = text.splitlines()[1]
    extra = [line.replace("p0,records/p0.tdms", "lost,records/not-there.tdms"),
             line.replace("p0,records/p0.tdms", "escape,../../../../etc/passwd.csv"),
             line.replace("p0,records/p0.tdms", "other,../good-a/records/p1.lvm"),
             # files whose names Snakemake would read as a wildcard or a path variable
             line.replace("p0,records/p0.tdms", "brace,records/p{x}.tdms"),
             line.replace("p0,records/p0.tdms", "angle,records/p<i>.tdms")]
    for name in ("p{x}.tdms", "p<i>.tdms"):
        shutil.copyfile(raw / "missing-file" / "records" / "p0.tdms",
                        raw / "missing-file" / "records" / name)
    sheet.write_text(text + "\n".join(extra) + "\n", encoding="utf8")
    # an invalid campaign.yaml (two problems at once)
    small(raw / "bad-yaml", 4)
    edit(raw / "bad-yaml" / "campaign.yaml", "facility: hover_stand", "facility: moon")
    edit(raw / "bad-yaml" / "campaign.yaml", "Hall: flap", "Hall: flapp")
    # a channel map naming a channel the files do not have
    small(raw / "bad-channels", 5)
    edit(raw / "bad-channels" / "campaign.yaml", "Hall: flap", "Hal: flap")
    # a malformed run sheet
    small(raw / "bad-sheet", 6)
    (raw / "bad-sheet" / "runsheet.csv").write_text("this is not,a run sheet\n1,2\n",
                                                    encoding="utf8")
    result = run(proj)
    return proj, result


def test_bad_data_is_reported_and_the_good_campaigns_run(project):
    proj, result = project
    out = result.stdout + result.stderr
    assert result.returncode == 0, out[-3000:]
    assert "Traceback" not in out
    assert "campaigns: 6 (4 ok, 2 failed)" in out
    assert "FAILED campaign bad-yaml" in out and "facility" in out and "channels" in out
    assert "FAILED campaign bad-sheet" in out and "runsheet.csv" in out
    assert "failed lost:" in out and "not-there.tdms" in out
    assert "failed escape:" in out and "leaves the campaign" in out
    assert "failed other:" in out
    assert "bad-channels [synthetic]: 0 of 5 records ok" in out and "'Hal'" in out
    for good in ("good-a", "good-b"):
        assert f"{good} [synthetic]: 5 of 5 records ok" in out
        assert (proj / "reports" / f"{good}.html").is_file()
        identified = rows(proj / "data/processed" / good / "identified.csv")
        assert any(r["parameter"] == "zeta" and float(r["value"]) > 0 for r in identified)
    index = (proj / "reports" / "index.html").read_text(encoding="utf8")
    assert "bad-yaml" in index and "moon" in index and "not a run sheet" not in index
    assert "bad-sheet" in index and "runsheet.csv" in index
    # no trace of another record's numbers in the failed rows
    points = {r["run_id"]: r for r in rows(proj / "data/processed/missing-file/test_points.csv")}
    assert "failed brace:" in out and "failed angle:" in out and "rename it" in out
    for run_id in ("lost", "escape", "other", "brace", "angle"):
        assert points[run_id]["status"] == "failed"
        assert points[run_id]["flap_amplitude_deg"] == ""
    preds = {r["run_id"]: r for r in rows(proj / "data/processed/missing-file/predictions.csv")}
    assert all(preds[r]["status"] == "failed" for r in ("lost", "escape", "other"))


def test_strict_exits_non_zero_and_a_second_run_does_nothing(project):
    proj, _ = project
    again = run(proj, "--strict")
    assert again.returncode == 3, again.stdout[-2000:] + again.stderr[-2000:]
    assert "up to date: nothing to do" in again.stdout
    assert "STRICT" in again.stderr and "Traceback" not in again.stdout + again.stderr


def test_check_names_every_problem(project):
    proj, _ = project
    raw = proj / "data" / "raw"
    for name, words in (("bad-yaml", ("facility", "Hall")), ("bad-sheet", ("runsheet.csv",)),
                        ("bad-channels", ("Hal",)), ("missing-file", ("not-there.tdms",
                                                                        "passwd"))):
        res = subprocess.run([PY, "-m", "smartrotor.cli.main", "check", str(raw / name)],
                             cwd=proj, env=env(), capture_output=True, text=True, timeout=300)
        assert res.returncode == 2, (name, res.stdout, res.stderr)
        text = res.stdout + res.stderr
        assert "Traceback" not in text
        for word in words:
            assert word in text, (name, word, text)
    good = subprocess.run([PY, "-m", "smartrotor.cli.main", "check", str(raw / "good-a")],
                          cwd=proj, env=env(), capture_output=True, text=True, timeout=300)
    assert good.returncode == 0, good.stdout + good.stderr


def _jobs(proj: Path) -> dict[str, int]:
    res = subprocess.run([SNAKEMAKE, "--dry-run", "--cores", "2", "--rerun-triggers", "mtime",
                          "params", "input", "code"], cwd=proj, env=env(), capture_output=True,
                         text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    jobs: dict[str, int] = {}
    text = res.stdout + res.stderr
    if "Job stats:" not in text:
        return jobs
    table = text.split("Job stats:")[1].split("total")[0].splitlines()[3:]
    for line in table:
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit():
            jobs[parts[0]] = int(parts[1])
    return jobs


def test_adding_a_record_reruns_only_its_own_jobs(project):
    proj, _ = project
    camp = proj / "data" / "raw" / "good-a"
    sheet = camp / "runsheet.csv"
    before = sheet.read_text(encoding="utf8")
    shutil.copy(camp / "records" / "p1.lvm", camp / "records" / "p9.lvm")
    line = before.splitlines()[2].replace("p1,records/p1.lvm", "p9,records/p9.lvm")
    assert line.startswith("p9,")
    sheet.write_text(before + line + "\n", encoding="utf8")
    try:
        jobs = _jobs(proj)
    finally:
        sheet.write_text(before, encoding="utf8")
        (camp / "records" / "p9.lvm").unlink()
    assert jobs == {"check_campaign": 1, "ingest_record": 1, "process_campaign": 1,
                    "identify_campaign": 1,
                    "predict_campaign": 1, "curves_campaign": 1, "report_campaign": 1,
                    "report_index": 1, "all": 1}, jobs


def test_removing_a_campaign_removes_its_page(project):
    proj, _ = project
    shutil.rmtree(proj / "data" / "raw" / "good-b")
    result = run(proj)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    assert not (proj / "reports" / "good-b.html").exists()
    assert not (proj / "reports" / "figures" / "good-b").exists()
    index = (proj / "reports" / "index.html").read_text(encoding="utf8")
    assert "good-b" not in index and "good-a" in index
    gathered = rows(proj / "data" / "processed" / "identified_parameters.csv")
    assert "good-b" not in {r["campaign"] for r in gathered}
    assert {"good-a", "missing-file"} <= {r["campaign"] for r in gathered}


def _tables(proj: Path) -> dict[str, bytes]:
    out = {}
    for path in sorted((proj / "data" / "processed").rglob("*")):
        if path.suffix in (".csv",) or (path.suffix == ".json" and path.parent.name == "records"):
            out[str(path.relative_to(proj))] = path.read_bytes()
    return out


def _kill_when(proj: Path, marker: str, timeout: float = 600.0) -> None:
    """Start the runner, SIGKILL its whole process group once its log shows ``marker``."""
    import signal
    import time

    proc = subprocess.Popen([PY, "-m", "smartrotor.pipeline.runner", "--cores", "2"], cwd=proj,
                            env=env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    logs = proj / "data" / "processed" / "logs"
    started = time.time() - 0.5
    t0 = time.monotonic()
    try:
        while time.monotonic() - t0 < timeout:
            found = sorted(logs.glob("run-*.log"), key=lambda p: p.stat().st_mtime) \
                if logs.is_dir() else []
            new = [p for p in found if p.stat().st_mtime >= started]
            if new and marker in new[-1].read_text(encoding="utf8", errors="ignore"):
                break
            if proc.poll() is not None:
                pytest.fail(f"the run ended before {marker!r} appeared in its log")
            time.sleep(0.05)
        else:
            pytest.fail(f"{marker!r} never appeared in the run's log")
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait()


def test_resume_after_sigkill_gives_a_clean_runs_tables(tmp_path):
    """Killed during ingest, resumed; then killed during identification, resumed."""
    from smartrotor.rig.campaign import make_rig_campaign

    raw = tmp_path / "raw-copy"
    responses = [dict(run_id=f"f{n}", file=f"records/f{n}.{ext}", series="freq-900rpm",
                      rpm=900, excitation_hz=15.0 * n, voltage_rms=95)
                 for n, ext in ((1, "tdms"), (2, "lvm"), (3, "csv"))]
    ringdowns = [dict(run_id="rd1", file="records/rd1.csv", series="bench", voltage_rms=30,
                      t_cut=0.2)]
    make_rig_campaign(raw / "rig", "froude", responses, ringdowns, seed=3)
    # the campaign's own rotor file: touching it reruns the identification (and the model)
    from smartrotor.config import resolve_rotor_path

    shutil.copy(resolve_rotor_path("froude"), raw / "rig" / "rotor.yaml")
    edit(raw / "rig" / "campaign.yaml", "rotor: froude", "rotor: rotor.yaml")
    clean = copy_project(tmp_path / "clean")
    shutil.rmtree(clean / "data/raw")
    shutil.copytree(raw, clean / "data/raw")
    assert run(clean).returncode == 0
    killed = copy_project(tmp_path / "killed")
    shutil.rmtree(killed / "data/raw")
    shutil.copytree(raw, killed / "data/raw")
    # the second time, the identification and what follows it are to be done again (deleting
    # them: Snakemake reruns on content, not on a touched file's time)
    out = "data/processed/rig/"
    downstream = (out + "identified.csv", out + "identification_points.csv",
                  out + "predictions.csv", out + "model_curves.csv",
                  "data/processed/identified_parameters.csv", "reports/rig.html",
                  "reports/index.html")
    for marker, redo in (("rule ingest_record:", ()), ("rule identify_campaign:", downstream)):
        for path in redo:
            (killed / path).unlink()
        _kill_when(killed, marker)
        again = run(killed)
        out = again.stdout + again.stderr
        assert again.returncode == 0, (marker, out[-3000:])
        assert "Traceback" not in out
        assert _tables(killed) == _tables(clean), marker


def test_snakemake_report_archive_holds_figures_and_captions(project, tmp_path):
    import zipfile

    proj, _ = project
    archive = tmp_path / "report.zip"
    res = subprocess.run([SNAKEMAKE, "--report", str(archive), "--cores", "1"], cwd=proj,
                         env=env(), capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-2000:]
    with zipfile.ZipFile(archive) as z:
        names = z.namelist()
        page = next(n for n in names if n.endswith("report.html"))
        html = z.read(page).decode("utf8", errors="ignore")
    assert sum(n.endswith(".svg") for n in names) >= 4          # series, ring-down figures
    assert any(n.endswith("test_points.csv") for n in names)
    # the captions (workflow/report/*.rst), rendered for the campaign
    assert "Figures of campaign good-a" in html
    assert "noise floor of each harmonic" in html


@pytest.fixture(scope="module")
def attacked(tmp_path_factory):
    """A good campaign beside inputs nobody listed, run once through the runner."""
    proj = copy_project(tmp_path_factory.mktemp("attacked"))
    raw = proj / "data" / "raw"
    small(raw / "good-a", 1)
    # a folder name no output path can carry: it stopped the whole workflow
    shutil.copytree(raw / "good-a", raw / "with space")
    # a rotor file leaving the campaign: /etc/passwd was read as a rotor
    shutil.copytree(raw / "good-a", raw / "rotor-escape")
    edit(raw / "rotor-escape" / "campaign.yaml", "rotor: froude",
         "rotor: ../../../../etc/passwd")
    # a record named on two rows (the second had the first one's numbers), in a spreadsheet
    # export (a BOM, empty rows)
    small(raw / "dup-file", 2, n=1)
    sheet = raw / "dup-file" / "runsheet.csv"
    lines = sheet.read_text(encoding="utf8").splitlines()
    sheet.write_text("\ufeff" + "\n".join([*lines, lines[1].replace("p0,", "p9,", 1),
                                            "," * lines[0].count(",")]) + "\n",
                     encoding="utf8")
    (raw / "stray.txt").write_text("not a campaign\n")
    return proj, run(proj)


def test_inputs_nobody_listed_are_named_and_the_good_campaign_runs(attacked):
    proj, result = attacked
    out = result.stdout + result.stderr
    assert result.returncode == 0, out[-3000:]
    assert "Traceback" not in out
    assert "campaigns: 4 (2 ok, 2 failed)" in out
    assert "FAILED campaign with space" in out and "not usable" in out
    assert "FAILED campaign rotor-escape" in out and "[rotor]" in out
    assert "root:" not in out                                  # nothing of /etc/passwd
    assert "dup-file [synthetic]: 3 of 4 records ok" in out
    assert "failed p9:" in out and "line 2" in out
    assert "good-a [synthetic]: 5 of 5 records ok" in out
    identified = rows(proj / "data/processed/good-a/identified.csv")
    assert any(r["parameter"] == "zeta" and float(r["value"]) > 0 for r in identified)
    index = (proj / "reports" / "index.html").read_text(encoding="utf8")
    assert "with space" in index and "rotor-escape" in index and "record p9 failed" in index
    points = {r["run_id"]: r for r in rows(proj / "data/processed/dup-file/test_points.csv")}
    assert points["p9"]["status"] == "failed" and points["p9"]["flap_amplitude_deg"] == ""
    for name, word in (("with space", "not usable"), ("rotor-escape", "leaves the campaign"),
                       ("dup-file", "also the record")):
        res = subprocess.run([PY, "-m", "smartrotor.cli.main", "check", str(proj / "data/raw"
                                                                              / name)],
                             cwd=proj, env=env(), capture_output=True, text=True, timeout=300)
        assert res.returncode == 2 and word in res.stdout, (name, res.stdout, res.stderr)


def test_a_record_replaced_by_an_older_file_is_ingested_again(attacked):
    """``cp -p`` of another record: an older time than the outputs, different numbers."""
    proj, _ = attacked
    assert _jobs(proj) == {}
    camp = proj / "data" / "raw" / "good-a"
    other = proj / "other"
    small(other, 7)
    target = camp / "records" / "p1.lvm"
    before, content = target.stat().st_mtime_ns, target.read_bytes()
    shutil.copy2(other / "records" / "p1.lvm", target)
    os.utime(target, ns=(before - 10**9, before - 10**9))
    assert target.read_bytes() != content
    jobs = _jobs(proj)
    assert jobs.get("ingest_record") == 1 and jobs.get("report_index") == 1, jobs
