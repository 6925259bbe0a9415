"""The chapters' table and glue helpers (liqdem.studies.tables) and the readers of liqdem.studies.sources."""

import json

import xarray as xr

from liqdem.studies import sources, tables


def test_plain_is_its_text_and_compares_by_it():
    assert repr(tables.Plain("0.745 / 0.783")) == "0.745 / 0.783"
    assert tables.Plain(3) == tables.Plain("3")
    assert tables.Plain("a") != tables.Plain("b")


def test_plain_reads_back_in_a_glue_text_role_as_itself():
    from IPython.core.formatters import format_display_data
    from myst_nb.core.variables import format_plain_text
    for text in ("0.020", "0.150", "0.20", "15, 12", "4000", "0.12 / 0.18 / 0.20", "1–3", "walls", "0.7", "[0.1]"):
        stored = format_display_data(tables.Plain(text))[0]["text/plain"]
        assert format_plain_text(stored, "") == text and format_plain_text(stored, "s") == text
    assert format_display_data(tables.Plain("walls"))[0]["text/plain"] == "walls"  # quoted only where needed
    assert tables.read_back("0.020") == "0.02" and tables.read_back("a b") == "a b"


def test_say_fills_the_template_of_the_case():
    t = {"ok": "met to {x}", "no": "not met ({x})"}
    assert tables.say(t, "no", x=0.5).text == "not met (0.5)"
    assert tables.say(t, "ok", x="0.010").text == "met to 0.010"


def test_seed_span_writes_runs_and_lists():
    assert tables.seed_span([3, 1, 2, 2]) == "1–3"
    assert tables.seed_span([1, 3, 7]) == "1 / 3 / 7"
    assert tables.seed_span([4]) == "4"
    assert tables.seed_span([]) == "–"


def test_html_table_escapes_and_scrolls():
    html = tables.html_table([["a<b", 1]], ["x & y", "n"]).data
    assert "<th>x &amp; y</th>" in html and "<td>a&lt;b</td><td>1</td>" in html
    assert 'style="overflow-x:auto"' in html
    assert "<td>a<b</td>" in tables.html_table([["a<b"]], ["x"], escape=False).data


def test_show_prints_the_missing_line_only_without_rows(capsys):
    tables.show(None, ["x"], "not there yet", "never {a}")
    tables.show([], ["x"], "never printed", "never {a}")
    assert capsys.readouterr().out == "not there yet\n"
    tables.show([[1]], ["x"], "never printed", "a = {a:.1f}", a=2)
    assert capsys.readouterr().out.endswith("a = 2.0\n")


def test_short_commit_and_values():
    assert tables.short_commit("0123456789abcdef-dirty") == "0123456789-dirty"
    assert tables.short_commit("abc") == "abc"
    assert tables.fmt_value(3) == "3" and tables.fmt_value(0.1234567891) == "0.123457" and tables.fmt_value(True) == "True"


def test_sources_read_what_is_there_and_none_otherwise(tmp_path):
    xr.Dataset({"a": ("x", [1.0, 2.0])}).to_netcdf(tmp_path / "f.nc")
    (tmp_path / "r.json").write_text(json.dumps({"k": 1}))
    assert float(sources.load_beyond("f.nc", tmp_path)["a"].sum()) == 3.0
    assert sources.load_beyond("missing.nc", tmp_path) is None
    assert sources.load_json(tmp_path / "r.json") == {"k": 1}
    assert sources.load_json(tmp_path / "none.json") is None
    assert (sources.beyond_dir() / "robustness.nc").exists()
    stages = [{"name": "expansion", "steps": 10}]
    assert sources.preparation_stages(xr.Dataset(attrs={"preparation_stages": json.dumps(stages)})) == stages
    assert sources.preparation_stages(xr.Dataset()) == []
