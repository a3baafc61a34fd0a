"""report.html in a real browser: headless Chromium loads the page of ``npmdm reproduce``.

Checks that every image decodes (``naturalWidth > 0``), what the reproduction and claims
tables render (their row counts, the verdict words, a known published value), and saves a screenshot as a CI artifact under
``results/browser/report.png``. Chromium comes from the distribution's packages
(``apt-get install -y chromium``; .ci/run installs it). Without it the test is skipped
locally, and fails in CI (``CI`` set), where it must run.
"""

from __future__ import annotations

import html
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from typer.testing import CliRunner

from npmdm_cli.cli import app
from npmdm_cli.published.claims import CLAIMS

ROOT = Path(__file__).resolve().parents[2]
ARTIFACTS = ROOT / "results" / "browser"
CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")

# Marks the page after load: every <img> that did not decode, and what the two tables render
# (their body rows, the claims' verdict column, and whether a cell reads the known value).
CHECK_SCRIPT = """
<script>
window.addEventListener("load", function () {
  var imgs = Array.from(document.images);
  var broken = imgs.filter(function (i) { return !i.complete || i.naturalWidth === 0; });
  function body(id) {
    var t = document.getElementById(id);
    if (!t) { return null; }
    return Array.from(t.querySelectorAll("tr")).filter(function (r) {
      return r.querySelector("td") !== null;
    });
  }
  function column(id, name) {
    var t = document.getElementById(id);
    if (!t) { return []; }
    var head = Array.from(t.querySelectorAll("th")).map(function (h) {
      return h.textContent.trim();
    });
    var i = head.indexOf(name);
    return (body(id) || []).map(function (r) {
      var c = r.querySelectorAll("td")[i];
      return c ? c.textContent.trim() : "";
    });
  }
  var cells = Array.from(document.querySelectorAll("td")).map(function (c) {
    return c.textContent.trim();
  });
  var rep = body("reproduction"), cl = body("claims");
  var out = document.createElement("pre");
  out.id = "browser-check";
  // the markers are split so that this script's own text does not match CHECK
  out.textContent = "BROWSER-" + "CHECK" + JSON.stringify({
    images: imgs.length, broken: broken.length,
    reproduction_rows: rep === null ? -1 : rep.length,
    claims_rows: cl === null ? -1 : cl.length,
    verdicts: column("claims", "verdict"),
    cells: cells
  }) + "END-" + "CHECK";
  document.body.appendChild(out);
});
</script>
"""
CHECK = re.compile(r"BROWSER-CHECK(.*?)END-CHECK", re.DOTALL)
# the verdict words of npmdm_cli.published.evaluation.verdict, as rendered in the claims table
VERDICTS = {"holds", "does not hold", "not run"}
# Table 2 of the thesis, old MRAC RMSE (nm): a published value the page must show
KNOWN_VALUE = "0.046"


def _chromium() -> str | None:
    for name in CANDIDATES:
        path = shutil.which(name)
        if path:
            return path
    return None


def _browser(tmp_path: Path) -> list[str]:
    exe = _chromium()
    if exe is None:
        if os.environ.get("CI"):
            pytest.fail("no chromium in CI: .ci/run must `apt-get install -y chromium`")
        pytest.skip("no chromium found (install it with `apt-get install -y chromium`)")
    return [
        exe,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--no-first-run",
        "--hide-scrollbars",
        f"--user-data-dir={tmp_path / 'chromium-profile'}",
    ]


def _dump_check(browser: list[str], page: Path) -> dict:
    """Load ``page`` with the check script appended; parse the mark it leaves in the DOM."""
    probe = page.with_name(page.stem + "_probe.html")
    probe.write_text(page.read_text().replace("</body>", CHECK_SCRIPT + "</body>"))
    dom = subprocess.run(
        [*browser, "--virtual-time-budget=10000", "--dump-dom", probe.as_uri()],
        capture_output=True,
        text=True,
        timeout=180,
    ).stdout
    m = CHECK.search(dom)
    assert m, f"the check script left no mark; DOM starts {dom[:300]!r}"
    return json.loads(html.unescape(m[1]), strict=False)


def assert_rendered_content(check: dict) -> None:
    """The rendered tables of the Table 2 page: one reproduction row per metric of Table 2
    (RMSE, max error), one claims row per claim with a verdict word, and Table 2's published
    old-MRAC RMSE among the cells."""
    assert check["reproduction_rows"] == 2, check["reproduction_rows"]
    assert check["claims_rows"] == len(CLAIMS), check["claims_rows"]
    assert len(check["verdicts"]) == len(CLAIMS)
    assert set(check["verdicts"]) <= VERDICTS, check["verdicts"]
    assert KNOWN_VALUE in check["cells"], "Table 2's 0.046 nm is not on the page"


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> Path:
    """The catalogue page of `npmdm reproduce --only 2` (Table 2: six runs, 4 s each)."""
    out = tmp_path_factory.mktemp("repro")
    result = CliRunner().invoke(app, ["reproduce", "--only", "2", "--results", str(out)])
    assert result.exit_code == 0, result.output
    return out / "report.html"


def test_report_loads_in_chromium(report, tmp_path):
    browser = _browser(tmp_path)
    check = _dump_check(browser, report)
    assert check["images"] >= 2 and check["broken"] == 0
    assert_rendered_content(check)
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    shot = ARTIFACTS / "report.png"
    shot.unlink(missing_ok=True)
    subprocess.run(
        [*browser, "--window-size=1280,2400", f"--screenshot={shot}", report.as_uri()],
        capture_output=True,
        timeout=180,
    )
    assert shot.is_file() and shot.stat().st_size > 10_000, "no screenshot written"


def test_a_broken_image_is_detected(report, tmp_path):
    """The check can fail: an image with a corrupt payload counts as broken."""
    browser = _browser(tmp_path)
    page = tmp_path / "broken.html"
    text = report.read_text()
    page.write_text(text.replace("data:image/png;base64,", "data:image/png;base64,AAAA", 1))
    assert _dump_check(browser, page)["broken"] == 1


def test_a_page_with_empty_tables_fails(report, tmp_path):
    """The content check can fail: the same page with the body rows of both tables removed."""
    browser = _browser(tmp_path)
    page = tmp_path / "empty.html"
    text = report.read_text()
    for table_id in ("reproduction", "claims"):
        start = text.index(f'id="{table_id}"')
        end = text.index("</table>", start)
        text = (
            text[:start]
            + re.sub(r"<tr>\s*<td.*?</tr>", "", text[start:end], flags=re.DOTALL)
            + text[end:]
        )
    page.write_text(text)
    check = _dump_check(browser, page)
    assert check["reproduction_rows"] == 0 and check["claims_rows"] == 0
    with pytest.raises(AssertionError):
        assert_rendered_content(check)
