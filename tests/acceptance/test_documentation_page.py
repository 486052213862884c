"""The FMU's documentation page reads well in a browser 1200 px wide (headless Chromium): no
sideways scrolling, and the description the widest column of the variable table."""
import re
import shutil
import subprocess
import zipfile

PROBE = """<script>window.onload = () => {
  const widths = [...document.querySelectorAll('th')].map(th => th.offsetWidth);
  document.body.insertAdjacentHTML('afterbegin', '<p id="probe">SCROLL ' + document.documentElement.scrollWidth +
    ' VIEW ' + document.documentElement.clientWidth + ' COLUMNS ' + widths.join(',') + '</p>');
};</script></body>"""


def test_the_page_fits_1200_px_and_the_description_is_the_widest_column(fmu, tmp_path):
    chromium = shutil.which("chromium")
    assert chromium, "Chromium is missing: scripts/test-all.sh installs Debian's chromium"
    with zipfile.ZipFile(fmu) as z:
        page = z.read("documentation/index.html").decode()
    probed = tmp_path / "index.html"
    probed.write_text(page.replace("</body>", PROBE))
    out = subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                          "--disable-background-networking", "--disable-component-update", "--disable-sync",
                          f"--user-data-dir={tmp_path / 'profile'}", "--window-size=1200,900", "--dump-dom",
                          probed.as_uri()], capture_output=True, text=True, timeout=120)
    found = re.search(r"SCROLL (\d+) VIEW (\d+) COLUMNS ([\d,]+)", out.stdout)
    assert found, out.stderr[-2000:]
    scroll, view = int(found.group(1)), int(found.group(2))
    columns = [int(w) for w in found.group(3).split(",")]
    assert scroll <= view, f"sideways scrolling: the page is {scroll} px wide in a {view} px window"
    assert columns[-1] == max(columns), f"the description column is not the widest: {columns}"
