"""report.html in a real browser: headless Chromium loads the page of ``npmdm reproduce``.

Checks that every image decodes (``naturalWidth > 0``), that the reproduction and claims
tables are present, and saves a screenshot as a CI artifact under
``results/browser/report.png``. Chromium comes from the distribution's packages
(``apt-get install -y chromium``; .ci/run installs it). Without it the test is skipped
locally, and fails in CI (``CI`` set), where it must run.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from typer.testing import CliRunner

from npmdm_cli.cli import app

ROOT = Path(__file__).resolve().parents[2]
ARTIFACTS = ROOT / "results" / "browser"
CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")

# Marks the page after load: every <img> that did not decode, and the tables present.
CHECK_SCRIPT = """
<script>
window.addEventListener("load", function () {
  var imgs = Array.from(document.images);
  var broken = imgs.filter(function (i) { return !i.complete || i.naturalWidth === 0; });
  var out = document.createElement("pre");
  out.id = "browser-check";
  out.textContent = "images=" + imgs.length + " broken=" + broken.length +
    " reproduction=" + !!document.getElementById("reproduction") +
    " claims=" + !!document.getElementById("claims");
  document.body.appendChild(out);
});
</script>
"""
CHECK = re.compile(r"images=(\d+) broken=(\d+) reproduction=(true|false) claims=(true|false)")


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


def _dump_check(browser: list[str], page: Path) -> tuple[int, int, bool, bool]:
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
    return int(m[1]), int(m[2]), m[3] == "true", m[4] == "true"


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> Path:
    """The catalogue page of `npmdm reproduce --only 2` (Table 2: six runs, 4 s each)."""
    out = tmp_path_factory.mktemp("repro")
    result = CliRunner().invoke(app, ["reproduce", "--only", "2", "--results", str(out)])
    assert result.exit_code == 0, result.output
    return out / "report.html"


def test_report_loads_in_chromium(report, tmp_path):
    browser = _browser(tmp_path)
    n_images, n_broken, has_reproduction, has_claims = _dump_check(browser, report)
    assert n_images >= 2 and n_broken == 0
    assert has_reproduction and has_claims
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
    html = report.read_text()
    page.write_text(html.replace("data:image/png;base64,", "data:image/png;base64,AAAA", 1))
    _, n_broken, _, _ = _dump_check(browser, page)
    assert n_broken == 1
