"""The index page: every configuration parameter with unit and source, campaigns, identified."""

from smartrotor.config import load_rotor, parameter_table
from smartrotor.report.html import format_number
from smartrotor.report.index import campaign_summary, flatten_parameters, write_index


def test_index_lists_every_parameter(tmp_path):
    tables = [parameter_table(load_rotor(n)) for n in ("froude", "mach")]
    page = write_index(tmp_path / "index.html", tables).read_text()
    for table in tables:
        rows = flatten_parameters({k: v for k, v in table.items()
                                   if k not in ("name", "description")})
        assert len(rows) == len(load_rotor(table["name"]).provenance)
        for row in rows:
            assert f"<code>{row['key']}</code>" in page
    assert "bender.layers[7].thickness" in page
    assert "No campaign has been processed yet" in page


def test_rotor_tables_collapsed_with_the_files_units(tmp_path):
    # reference: config/rotors/froude.yaml gives the linkage arm as 54 mil = 0.0013716 m
    page = write_index(tmp_path / "index.html", [load_rotor("froude")]).read_text()
    assert "<details>" in page and "<details open" not in page
    row = page[page.index("<code>bender.linkage_arm</code>"):][:400]
    assert "0.001372" in row and "54 mil" in row


def test_format_number():
    assert format_number(0.000137160) == "0.0001372"
    assert format_number(2) == "2"
    assert format_number("a<b") == "a<b"          # plain text: the template escapes it
    assert format_number(float("nan")) == ""


def test_campaign_summary_counts_failed_records(tmp_path):
    folder = tmp_path / "camp"
    folder.mkdir()
    (folder / "test_points.csv").write_text("run_id,status\na,ok\nb,failed\nc,ok\n")
    (folder / "ringdowns.csv").write_text("run_id,status\nr1,ok\n")
    summary = campaign_summary(folder)
    assert summary["name"] == "camp"
    assert summary["summary"] == "3 response records (1 failed); 1 ring-down record"


def test_index_marks_synthetic_campaigns_and_errors(built_report):
    _, pages, _ = built_report
    text = pages[0].read_text(encoding="utf8")
    assert pages[0].name == "index.html"
    assert text.count('<span class="badge">synthetic</span>') == 3    # banner + 2 campaigns
    assert 'href="rig-small.html"' in text and "error: failed:" in text


def test_identified_value_and_interval_share_their_decimals():
    """Found in review: '0.3702 | 0.37 – 0.3703' and a measured 0.19998 shown as '0.2'."""
    from smartrotor.report.html import format_fixed, format_interval, identified_view

    assert format_fixed(0.19998) == "0.2000" and format_fixed(0.3702) == "0.3702"
    assert format_interval(0.37001, 0.37031, like=0.3702) == "0.3700 – 0.3703"
    v = identified_view({"parameter": "mu_no_bearing", "value": "0.3702", "ci_low": "0.37001",
                         "ci_high": "0.37031", "status": "ok"})
    assert (v["value"], v["interval"]) == ("0.3702", "0.3700 – 0.3703")
    assert format_fixed(2.5e-7) == format_number(2.5e-7)          # outside 1e-4 ... 1e6
    assert format_fixed(0.99996) == "1.000" and format_fixed(9.99996) == "10.00"
