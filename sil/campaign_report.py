"""The campaign report: `report/campaign.html` with PNGs — the verdict and its interval, percentile
tables, a histogram of each metric, convergence time and final error against each dispersed input,
and the failed and worst runs with links to their folders, bags and reports."""

from __future__ import annotations

import html
import math
import os
import subprocess
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from sil.criteria import Criteria

HIST_METRICS = (
    "pointing_error_final_deg",
    "pointing_error_max_deg",
    "convergence_time_s",
    "corner_displacement_max_fraction",
    "actuator_saturation_time_s",
    "spin_rate_final_radps",
    "transverse_rate_final_radps",
    "real_time_factor",
)
SCATTER_OUTPUTS = ("convergence_time_s", "pointing_error_final_deg")
WORST_BY = "pointing_error_final_deg"
REPORTED_RUNS = 5  # failed first, then the worst by WORST_BY: each gets its `sil report`


def _finite(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _inputs(rows: Sequence[Mapping[str, Any]], keys: Sequence[str]) -> dict[str, list[float | None]]:
    """Dispersed inputs as scalar columns (a list key becomes key[i])."""
    cols: dict[str, list[float | None]] = {}
    for k in keys:
        first = rows[0].get(k)
        if isinstance(first, list):
            for i in range(len(first)):
                cols[f"{k}[{i}]"] = [r[k][i] if isinstance(r.get(k), list) else None for r in rows]
        else:
            cols[k] = [r.get(k) for r in rows]
    return cols


def _histograms(rows: Sequence[Mapping[str, Any]], png: Path) -> bool:
    metrics = [m for m in HIST_METRICS if any(_finite(r.get(m)) for r in rows)]
    if not metrics:
        return False
    ncol = 2
    nrow = math.ceil(len(metrics) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(10, 2.6 * nrow), squeeze=False)
    for ax, m in zip(axes.flat, metrics, strict=False):
        ok = [float(r[m]) for r in rows if _finite(r.get(m)) and r.get("criteria_met")]
        bad = [float(r[m]) for r in rows if _finite(r.get(m)) and not r.get("criteria_met")]
        ax.hist([ok, bad], bins=20, stacked=True, color=["tab:blue", "tab:red"], label=["met", "failed"])
        ax.set_title(m, fontsize=9)
        ax.tick_params(labelsize=8)
    for ax in list(axes.flat)[len(metrics) :]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    plt.close(fig)
    return True


def _scatter(
    rows: Sequence[Mapping[str, Any]], inputs: Mapping[str, list[Any]], output: str, png: Path
) -> bool:
    """`output` against each dispersed input, four panels a row; red: failed, ▲ at the top: none."""
    ys = [r.get(output) for r in rows]
    if not inputs or not any(_finite(y) for y in ys):
        return False
    names = list(inputs)
    ncol = min(4, len(names))
    nrow = math.ceil(len(names) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.2 * ncol, 2.6 * nrow), squeeze=False)
    met = [bool(r.get("criteria_met")) for r in rows]
    top = max(float(y) for y in ys if y is not None and _finite(y))
    for ax, name in zip(axes.flat, names, strict=False):
        for flag, color in ((True, "tab:blue"), (False, "tab:red")):
            pts = [
                (x, y)
                for x, y, m in zip(inputs[name], ys, met, strict=True)
                if m is flag and _finite(x) and _finite(y)
            ]
            if pts:
                ax.scatter(*zip(*pts, strict=True), s=10, color=color)
            miss = [
                x
                for x, y, m in zip(inputs[name], ys, met, strict=True)
                if m is flag and _finite(x) and y is None
            ]
            if miss:
                ax.scatter(miss, [top] * len(miss), marker="^", s=16, color=color)
        ax.set_xlabel(name, fontsize=8)
        ax.set_ylabel(output, fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(names) :]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(png, dpi=80)
    plt.close(fig)
    return True


def _run_report(run_dir: Path) -> Path | None:
    """`sil report` of one run (the campaign runs with --no-report)."""
    report = run_dir / "report" / "report.html"
    if report.is_file():
        return report
    if not (run_dir / "bag").is_dir():
        return None
    p = subprocess.run(
        [sys.executable, "-m", "sil.cli", "report", str(run_dir)], capture_output=True, text=True, timeout=600
    )
    return report if p.returncode == 0 and report.is_file() else None


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, list):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    return html.escape(str(v))


def write_report(
    out: Path, rows: Sequence[Mapping[str, Any]], result: Mapping[str, Any], criteria: Criteria
) -> Path:
    rep = out / "report"
    rep.mkdir(exist_ok=True)
    dispersed = list(result.get("dispersions") or {})
    base_keys = []
    for k in dispersed:  # 'a.b[1]' is drawn into the row as 'a.b'
        b = k.split("[")[0]
        if b not in base_keys:
            base_keys.append(b)
    inputs = _inputs(rows, base_keys)
    has_hist = _histograms(rows, rep / "histograms.png")
    scatters = [o for o in SCATTER_OUTPUTS if _scatter(rows, inputs, o, rep / f"inputs_{o}.png")]

    failed = [r for r in rows if not r.get("criteria_met")]
    ranked = sorted(
        (r for r in rows if r.get("criteria_met")),
        key=lambda r: -float(r[WORST_BY]) if _finite(r.get(WORST_BY)) else 0.0,
    )
    shown = (failed + ranked)[:REPORTED_RUNS] if failed else ranked[:REPORTED_RUNS]

    def link(path: Path, text: str) -> str:
        return f'<a href="{html.escape(os.path.relpath(path, rep))}">{html.escape(text)}</a>'

    v = result["verdict"]
    lo, hi = v["interval"]
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'><title>campaign "
        + html.escape(str(result["scenario"]))
        + "</title><style>body{font-family:sans-serif;max-width:1100px;margin:auto}"
        "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:2px 6px}"
        ".pass{color:#060}.fail{color:#a00}</style></head><body>",
        f"<h1>Campaign: {html.escape(str(result['scenario']))}</h1>",
        f"<p>{result['runs']} runs, hash <code>{result['campaign_sha256'][:12]}</code>; wall time this "
        f"session {result['wall_time_s']} s, {result['runs_per_hour'] or '-'} runs/h with "
        f"{result['workers'] or 'a remote cluster'} worker(s).</p>",
    ]
    word = "PASS" if v["passed"] else "FAIL"
    if criteria.checks:
        parts.append(
            f"<h2 class='{word.lower()}'>{word}: {v['successes']}/{v['runs']} runs meet every criterion</h2>"
            f"<p>Success fraction {v['success_fraction']:.3f}; {v['confidence']:.0%} Clopper–Pearson "
            f"interval [{lo:.3f}, {hi:.3f}]; required: lower bound ≥ {v['required_success_probability']}."
            "</p><ul>"
            + "".join(f"<li><code>{html.escape(c.text)}</code></li>" for c in criteria.checks)
            + "</ul>"
        )
    else:
        parts.append(
            f"<h2 class='{word.lower()}'>{word}: no criteria; every run completed: {v['passed']}</h2>"
        )
    if dispersed:
        parts.append("<h2>Dispersions</h2><table><tr><th>key</th><th>distribution</th></tr>")
        for k, d in (result.get("dispersions") or {}).items():
            parts.append(f"<tr><td>{html.escape(k)}</td><td>{_fmt(d)}</td></tr>")
        parts.append("</table>")
    pct = result["percentiles"]
    if pct:
        cols = [c for c in next(iter(pct.values())) if c != "n"]
        parts.append("<h2>Percentiles</h2><table><tr><th>metric</th><th>n</th>")
        parts.append("".join(f"<th>{c}</th>" for c in cols) + "</tr>")
        for m, row in pct.items():
            parts.append(
                f"<tr><td>{m}</td><td>{row['n']}</td>"
                + "".join(f"<td>{_fmt(row[c])}</td>" for c in cols)
                + "</tr>"
            )
        parts.append("</table>")
    if has_hist:
        parts.append("<h2>Histograms</h2><img src='histograms.png' alt='histograms'>")
    for o in scatters:
        parts.append(f"<h2>{o} against each dispersed input</h2>")
        parts.append("<p>red: failed; ▲ at the top: none (never converged).</p>")
        parts.append(f"<img src='inputs_{o}.png' alt='{o}'>")
    title = "Failed runs, then the worst" if failed else f"Worst runs by {WORST_BY}"
    parts.append(
        f"<h2>{title}</h2><table><tr><th>seed</th><th>folder</th><th>bag</th><th>report</th>"
        f"<th>{WORST_BY}</th><th>convergence_time_s</th><th>exit_status</th><th>failed checks</th></tr>"
    )
    for r in shown:
        run_dir = Path(r["run_dir"])
        report = _run_report(run_dir)
        parts.append(
            f"<tr><td>{r['seed']}</td><td>{link(run_dir, run_dir.name)}</td>"
            f"<td>{link(run_dir / 'bag', 'bag') if (run_dir / 'bag').is_dir() else '-'}</td>"
            f"<td>{link(report, 'report') if report else '-'}</td>"
            f"<td>{_fmt(r.get(WORST_BY))}</td><td>{_fmt(r.get('convergence_time_s'))}</td>"
            f"<td>{_fmt(r.get('exit_status'))}</td>"
            f"<td>{_fmt('; '.join(r.get('failed_checks') or []))}</td></tr>"
        )
    parts.append(
        "</table><h2>Every run</h2><p>" + link(out / "campaign.csv", "campaign.csv") + "</p></body></html>"
    )
    page = rep / "campaign.html"
    page.write_text("\n".join(parts))
    return page
