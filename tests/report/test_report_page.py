"""The run report opens in headless Chromium and every image on it loads."""

import json
import re
import shutil
import subprocess

import h5py
import pytest

pytestmark = pytest.mark.slow

CHECK = """<script>
window.addEventListener('load', () => {
  const r = [...document.images].map(i => [i.getAttribute('src'), i.complete, i.naturalWidth]);
  const first = document.querySelector('h1').nextElementSibling;
  const p = document.createElement('pre'); p.id = 'imgcheck';
  p.textContent = JSON.stringify({imgs: r, first: first ? first.id : null});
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
    got = json.loads(m.group(1).replace("&quot;", '"'))
    assert got["first"] == "summary", "the summary card is not the first content under the title"
    imgs = got["imgs"]
    assert len(imgs) == len(srcs)
    broken = [s for s, complete, w in imgs if not (complete and w > 0)]
    assert not broken, f"images that did not load: {broken}"


def test_summary_card_is_first_and_its_numbers_are_results_json(tiny_chain):
    """The card is the first content under the title; each number it shows carries its exact
    value, which must equal results.json's, and shows that value at its printed precision."""
    import html as html_mod

    _, run = tiny_chain
    page = (run / "report" / "index.html").read_text()
    res = json.loads((run / "results.json").read_text())
    after_title = page.split("</h1>", 1)[1].lstrip()
    assert after_title.startswith("<section id='summary'"), after_title[:200]
    card = after_title.split("</section>", 1)[0]
    found = re.findall(r"<span data-key='([^']+)' data-value='([^']+)'>([^<]+)</span>", card)
    keys = {k for k, _, _ in found}
    assert {"crr_effective", "crr_signed", "crr_tyre_loss", "fz_n", "wheel_load_n", "speed_kmh"} <= keys
    for key, value, shown in found:
        assert float(value) == res[key], key
        assert abs(float(html_mod.unescape(shown)) - res[key]) <= 5e-4 * abs(res[key]) + 0.05, (key, shown)
    # every check is PASS, outside, or says why it does not apply, and links to its section
    checks = re.findall(r"<tr><td>([^<]+)</td><td>[^<]*</td><td>(.*?)</td><td><a href='#([^']+)'>", card)
    assert len(checks) >= 4, card
    for name, verdict, anchor in checks:
        assert ("PASS" in verdict or "outside" in verdict or "does not apply: " in verdict), name
        assert f"id='{anchor}'" in page, anchor
    assert "energy audit" in card and "added mass" in card and "stiffness" in card
    # the tiny run folds its long Prony terms (tests/sim/test_sim_prony_fold.py): the card names them
    with h5py.File(run / "sim.h5") as f:
        folded = json.loads(f.attrs["meta_json"])["prony_folded"]
    assert folded and "Prony terms acting as springs" in card
    for name, taus in folded.items():
        assert f"{name} {', '.join(f'{t:.3g}' for t in taus)} s" in card


def test_summary_card_shows_the_ensemble_interval_of_its_condition(tiny_chain, tmp_path):
    """A run inside a sweep folder: the card quotes the ensemble.csv row of its own condition."""
    import shutil

    from tirerr_cli.report.html import build_report

    cfg, run = tiny_chain
    point = tmp_path / "sweep" / "seed-1_speed_kmh-60"
    shutil.copytree(run, point)
    cols = ["vehicle.speed_kmh", "road.surface", "n_seeds", "crr_effective_mean", "crr_effective_ci95_low",
            "crr_effective_ci95_high", "crr_signed_mean", "crr_signed_ci95_low", "crr_signed_ci95_high"]
    other = ["90", cfg.road.surface, "5", "0.2", "0.1", "0.3", "0.02", "0.01", "0.03"]
    mine = [str(cfg.vehicle.speed_kmh), cfg.road.surface, "5", "0.15", "0.125", "0.175", "0.03", "0.025", "0.035"]
    (tmp_path / "sweep" / "ensemble.csv").write_text(
        ",".join(cols) + "\n" + ",".join(other) + "\n" + ",".join(mine) + "\n")
    card = build_report(cfg, point).read_text().split("</section>", 1)[0]
    assert "ensemble of 5 seeds: mean 0.15, 95 % CI [0.125, 0.175]" in card
    assert "ensemble of 5 seeds: mean 0.03, 95 % CI [0.025, 0.035]" in card
    assert "0.2," not in card
