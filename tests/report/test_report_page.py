"""The run report opens in headless Chromium and every image on it loads."""

import json
import re
import shutil
import subprocess

import pytest

pytestmark = pytest.mark.slow

CHECK = """<script>
window.addEventListener('load', () => {
  const r = [...document.images].map(i => [i.getAttribute('src'), i.complete, i.naturalWidth]);
  const p = document.createElement('pre'); p.id = 'imgcheck'; p.textContent = JSON.stringify(r);
  document.body.appendChild(p);
});
</script>"""


def test_report_sections_and_images_load_in_chromium(tiny_chain, tmp_path):
    _, run = tiny_chain
    page = run / "report" / "index.html"
    html = page.read_text()
    for title in ("Materials", "Tyre mesh", "Road", "Simulation", "Rolling resistance"):
        assert title in html, title
    srcs = re.findall(r"<img src='([^']+)'", html)
    assert len(srcs) >= 8
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        pytest.skip("chromium not installed (make test installs it with apt-get where it can)")
    probe = page.with_name("_imgcheck.html")
    probe.write_text(html.replace("</body>", CHECK + "</body>"))
    out = subprocess.run(
        [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         f"--user-data-dir={tmp_path / 'chr'}", "--virtual-time-budget=10000", "--dump-dom", probe.as_uri()],
        capture_output=True, text=True, timeout=120,
    )
    m = re.search(r'<pre id="imgcheck">(.*?)</pre>', out.stdout, re.S)
    assert m, out.stderr[-2000:]
    imgs = json.loads(m.group(1).replace("&quot;", '"'))
    assert len(imgs) == len(srcs)
    broken = [s for s, complete, w in imgs if not (complete and w > 0)]
    assert not broken, f"images that did not load: {broken}"
